#include "semex/perception/place_classifier.hpp"

#include <libsvm/svm.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>

#include "semex/base/atomic_file.hpp"
#include "semex/base/error.hpp"
#include "semex/perception/histogram_kernels.hpp"

namespace semex::perception {
namespace {

constexpr char kMagic[8] = {'S', 'E', 'M', 'E', 'X', 'M', 'D', 'L'};

void Quiet(const char*) {}

double KernelValue(const std::string& kernel, double base, double gamma) {
  return kernel == "intersection" ? base : std::exp(-gamma * base);
}

void CheckPyramidGrid(const ClassifierConfig& c) {
  if (c.pyramid_rows < 1 || c.pyramid_columns < 1 || c.pyramid_rows * c.pyramid_columns > 64) {
    throw std::invalid_argument("the pyramid grid needs 1..64 cells (rows and columns >= 1)");
  }
}

void CheckConfig(const ClassifierConfig& c) {
  semex::CheckConfig(c, "classifier");  // every number in its range (ClassifierConfig's VisitConfig)
  CheckFeatureConfig(c.features);
  if (c.kernel != "chi2" && c.kernel != "rbf" && c.kernel != "intersection") {
    throw std::invalid_argument("kernel '" + c.kernel + "' is not one of chi2, rbf, intersection");
  }
  if (c.c_grid.empty() || c.gamma_grid.empty()) throw std::invalid_argument("empty C or gamma grid");
  CheckPyramidGrid(c);
  if (c.cv_folds < 2) throw std::invalid_argument("cv_folds must be at least 2");
  for (const auto& [name, w] : c.class_weights) {
    if (!(w > 0) || !std::isfinite(w)) throw std::invalid_argument("class weight of '" + name + "' must be a positive number");
  }
}

template <typename T>
void PutBlob(std::string* out, const T* data, size_t n) {
  const std::uint64_t bytes = n * sizeof(T);
  out->append(reinterpret_cast<const char*>(&bytes), sizeof(bytes));
  out->append(reinterpret_cast<const char*>(data), bytes);
}

// A block written by PutBlob: its bytes in `in` at *pos, checked against the size the header
// implies; *pos moves past it. No copy: the caller reads the block where it lies.
template <typename T>
const char* BlobAt(std::string_view in, size_t* pos, size_t expected, const std::string& path, const char* what) {
  std::uint64_t bytes = 0;
  if (*pos + sizeof(bytes) > in.size()) throw Error(path, what, "truncated model file");
  std::memcpy(&bytes, in.data() + *pos, sizeof(bytes));
  *pos += sizeof(bytes);
  // The header's count first against what is left (a count near 2^64 / sizeof(T) would wrap
  // the product round to a size that matches).
  if (expected > (in.size() - *pos) / sizeof(T) || bytes != expected * sizeof(T) || bytes > in.size() - *pos) {
    throw Error(path, what, "block size " + std::to_string(bytes) + " does not match the header");
  }
  const char* at = in.data() + *pos;
  *pos += bytes;
  return at;
}

template <typename T>
std::vector<T> GetBlob(std::string_view in, size_t* pos, size_t expected, const std::string& path, const char* what) {
  const char* at = BlobAt<T>(in, pos, expected, path, what);
  std::vector<T> v(expected);
  if (expected > 0) std::memcpy(v.data(), at, expected * sizeof(T));
  return v;
}

}  // namespace

PyramidGrid PyramidGridOf(const ClassifierConfig& config) {
  if (!config.spatial_pyramid) return {};
  return {config.pyramid_rows, config.pyramid_columns};
}

cv::Mat BagOfWordsDescriptors(const ImageFeatures& f, std::vector<cv::Point2f>* points) {
  cv::Mat d = DescriptorsAsFloat(f);
  if (points) {
    points->clear();
    for (const cv::KeyPoint& k : f.keypoints) points->push_back(k.pt);
  }
  if (f.grid_descriptors.empty()) return d;
  cv::Mat g;
  f.grid_descriptors.convertTo(g, CV_32F);
  if (points) points->insert(points->end(), f.grid_points.begin(), f.grid_points.end());
  if (d.empty()) return g;
  cv::Mat both;
  cv::vconcat(d, g, both);
  return both;
}

std::vector<float> ImageHistogram(const Vocabulary& vocabulary, const ImageFeatures& f, const PyramidGrid& grid) {
  std::vector<cv::Point2f> pts;
  const cv::Mat d = BagOfWordsDescriptors(f, &pts);
  const std::vector<int> words = d.empty() ? std::vector<int>{} : vocabulary.Assign(d);
  std::vector<float> whole = vocabulary.HistogramOfWords(words);
  const int cells = grid.cells();
  if (cells <= 0) return whole;
  // Level 0 (the whole image) weighs one half; the grid's cells (2 x 3 by default: upper and
  // lower halves of the left, middle and right thirds) share the other half.
  const int K = vocabulary.size();
  std::vector<float> out(static_cast<size_t>((cells + 1) * K), 0.f);
  for (int k = 0; k < K; ++k) out[static_cast<size_t>(k)] = 0.5f * whole[static_cast<size_t>(k)];
  if (d.empty()) return out;
  const double w = std::max(1, f.image_width), h = std::max(1, f.image_height);
  std::vector<std::vector<float>> cell(static_cast<size_t>(cells), std::vector<float>(static_cast<size_t>(K), 0.f));
  for (size_t i = 0; i < words.size(); ++i) {
    const int col = std::clamp(static_cast<int>(grid.columns * pts[i].x / w), 0, grid.columns - 1);
    const int row = std::clamp(static_cast<int>(grid.rows * pts[i].y / h), 0, grid.rows - 1);
    cell[static_cast<size_t>(row * grid.columns + col)][static_cast<size_t>(words[i])] +=
        vocabulary.tf_idf() ? vocabulary.idf()[static_cast<size_t>(words[i])] : 1.f;
  }
  for (int t = 0; t < cells; ++t) {
    double sum = 0.0;
    for (const float x : cell[static_cast<size_t>(t)]) sum += x;
    if (sum <= 0) continue;
    for (int k = 0; k < K; ++k) {
      out[static_cast<size_t>((t + 1) * K + k)] = static_cast<float>(cell[static_cast<size_t>(t)][static_cast<size_t>(k)] / sum / (2.0 * cells));
    }
  }
  return out;
}

struct PlaceClassifier::Impl {
  std::vector<std::string> classes;
  ClassifierConfig config;
  Vocabulary vocabulary;
  TrainingSummary summary;
  double gamma = 1.0, c = 1.0;
  // SVM (one-vs-one), in libsvm's layout.
  int nr_class = 0;
  std::vector<int> labels, n_sv;
  std::vector<double> rho, prob_a, prob_b;
  std::vector<std::vector<double>> sv_coef;      // [nr_class - 1][l]
  std::vector<std::vector<float>> sv_hist;       // [l][K]
  std::vector<DenseTotals> sv_totals;            // [l], for the sparse kernel
  std::vector<float> sv_bin_major;               // [K][l]: sv_hist bin by bin, for KernelBases
  // The libsvm view of it (points into the vectors above).
  std::vector<svm_node> sv_nodes;                // 2 per SV: {0, i+1}, {-1, 0}
  std::vector<svm_node*> sv_ptrs;
  std::vector<double*> coef_ptrs;
  svm_model model{};

  void BuildModel() {
    const int l = static_cast<int>(sv_hist.size());
    sv_totals.clear();
    for (const std::vector<float>& h : sv_hist) sv_totals.push_back(Totals(h));
    sv_bin_major = BinMajor(sv_hist);
    sv_nodes.assign(static_cast<size_t>(2 * l), svm_node{-1, 0.0});
    sv_ptrs.resize(static_cast<size_t>(l));
    for (int i = 0; i < l; ++i) {
      sv_nodes[static_cast<size_t>(2 * i)] = {0, static_cast<double>(i + 1)};
      sv_ptrs[static_cast<size_t>(i)] = &sv_nodes[static_cast<size_t>(2 * i)];
    }
    coef_ptrs.clear();
    for (auto& row : sv_coef) coef_ptrs.push_back(row.data());
    std::memset(&model, 0, sizeof(model));
    model.param.svm_type = C_SVC;
    model.param.kernel_type = PRECOMPUTED;
    model.param.C = c;
    model.nr_class = nr_class;
    model.l = l;
    model.SV = sv_ptrs.data();
    model.sv_coef = coef_ptrs.data();
    model.rho = rho.data();
    model.probA = prob_a.data();
    model.probB = prob_b.data();
    model.label = labels.data();
    model.nSV = n_sv.data();
    model.free_sv = 0;
  }
};

PlaceClassifier::PlaceClassifier() : impl_(std::make_unique<Impl>()) {}
PlaceClassifier::~PlaceClassifier() = default;
PlaceClassifier::PlaceClassifier(PlaceClassifier&&) noexcept = default;
PlaceClassifier& PlaceClassifier::operator=(PlaceClassifier&&) noexcept = default;

const std::vector<std::string>& PlaceClassifier::classes() const { return impl_->classes; }
const ClassifierConfig& PlaceClassifier::config() const { return impl_->config; }
const Vocabulary& PlaceClassifier::vocabulary() const { return impl_->vocabulary; }
TrainingSummary& PlaceClassifier::summary() { return impl_->summary; }
const TrainingSummary& PlaceClassifier::summary() const { return impl_->summary; }

PlaceClassifier PlaceClassifier::Train(const std::vector<TrainingImage>& images, const std::vector<std::string>& classes,
                                       const ClassifierConfig& config,
                                       const std::function<void(const std::string&, int, int)>& progress) {
  CheckConfig(config);
  const auto t0 = std::chrono::steady_clock::now();
  if (classes.size() < 2) throw std::invalid_argument("a classifier needs at least two classes");
  // Training uses the images that have features (featureless ones are HTC by rule).
  std::vector<const TrainingImage*> used;
  for (const TrainingImage& im : images) {
    if (im.class_index < 0 || im.class_index >= static_cast<int>(classes.size())) {
      throw std::invalid_argument("training image with class index " + std::to_string(im.class_index));
    }
    if (static_cast<int>(im.features.size()) >= std::max(1, config.min_keypoints)) used.push_back(&im);
  }
  std::vector<int> per_class(classes.size(), 0);
  for (const TrainingImage* im : used) ++per_class[static_cast<size_t>(im->class_index)];
  int present = 0;
  for (const int n : per_class) present += n > 0;
  if (present < 2) throw std::invalid_argument("training images cover fewer than two classes");
  PlaceClassifier out;
  Impl& m = *out.impl_;
  m.classes = classes;
  m.config = config;
  if (progress) progress("vocabulary", 0, 1);
  std::vector<cv::Mat> sets;
  for (const TrainingImage* im : used) sets.push_back(BagOfWordsDescriptors(im->features, nullptr));
  m.vocabulary = Vocabulary::Train(sets, config.vocabulary);
  if (progress) progress("vocabulary", 1, 1);
  const int l = static_cast<int>(used.size());
  std::vector<std::vector<float>> hist(static_cast<size_t>(l));
  tbb::parallel_for(0, l, [&](int i) {
    hist[static_cast<size_t>(i)] = ImageHistogram(m.vocabulary, used[static_cast<size_t>(i)]->features, PyramidGridOf(config));
  });
  // Pairwise kernel bases.
  std::vector<double> base(static_cast<size_t>(l) * l);
  std::vector<SparseHistogram> sparse(static_cast<size_t>(l));
  std::vector<DenseTotals> totals(static_cast<size_t>(l));
  tbb::parallel_for(0, l, [&](int i) {
    sparse[static_cast<size_t>(i)] = Sparse(hist[static_cast<size_t>(i)]);
    totals[static_cast<size_t>(i)] = Totals(hist[static_cast<size_t>(i)]);
  });
  tbb::parallel_for(0, l, [&](int i) {
    for (int j = 0; j <= i; ++j) {
      const double b = KernelBase(config.kernel, sparse[static_cast<size_t>(i)], hist[static_cast<size_t>(j)].data(), totals[static_cast<size_t>(j)]);
      base[static_cast<size_t>(i) * l + j] = b;
      base[static_cast<size_t>(j) * l + i] = b;
    }
  });
  double mean = 0.0;
  for (const double b : base) mean += b;
  mean /= static_cast<double>(base.size());
  if (!(mean > 0)) mean = 1.0;
  // The libsvm problem over a precomputed kernel matrix.
  std::vector<svm_node> x_space(static_cast<size_t>(l) * (l + 2));
  std::vector<svm_node*> x(static_cast<size_t>(l));
  std::vector<double> y(static_cast<size_t>(l));
  auto fill = [&](double gamma) {
    for (int i = 0; i < l; ++i) {
      svm_node* row = &x_space[static_cast<size_t>(i) * (l + 2)];
      row[0] = {0, static_cast<double>(i + 1)};
      for (int j = 0; j < l; ++j) row[j + 1] = {j + 1, KernelValue(config.kernel, base[static_cast<size_t>(i) * l + j], gamma)};
      row[l + 1] = {-1, 0.0};
      x[static_cast<size_t>(i)] = row;
      y[static_cast<size_t>(i)] = used[static_cast<size_t>(i)]->class_index;
    }
  };
  svm_problem prob;
  prob.l = l;
  prob.x = x.data();
  prob.y = y.data();
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = PRECOMPUTED;
  param.cache_size = 200;
  param.eps = 1e-3;
  param.shrinking = 1;
  // Per-class C multipliers (libsvm's -wi), for the classes this training set has.
  std::vector<int> weight_label;
  std::vector<double> weight;
  for (size_t k = 0; k < classes.size(); ++k) {
    const auto it = config.class_weights.find(classes[k]);
    if (it == config.class_weights.end() || per_class[k] == 0) continue;
    weight_label.push_back(static_cast<int>(k));
    weight.push_back(it->second);
  }
  param.nr_weight = static_cast<int>(weight.size());
  param.weight_label = weight_label.empty() ? nullptr : weight_label.data();
  param.weight = weight.empty() ? nullptr : weight.data();
  svm_set_print_string_function(&Quiet);
  const std::vector<double> gammas = config.kernel == "intersection" ? std::vector<double>{1.0} : config.gamma_grid;
  double best_acc = -1.0, best_c = config.c_grid.front(), best_gamma = gammas.front() / mean;
  const int total = static_cast<int>(gammas.size() * config.c_grid.size());
  int done = 0;
  std::vector<double> target(static_cast<size_t>(l));
  for (const double g : gammas) {
    const double gamma = g / mean;
    fill(gamma);
    for (const double cval : config.c_grid) {
      param.C = cval;
      param.probability = 0;
      std::srand(static_cast<unsigned>(config.seed));  // libsvm shuffles folds with rand()
      svm_cross_validation(&prob, &param, config.cv_folds, target.data());
      int correct = 0;
      for (int i = 0; i < l; ++i) correct += target[static_cast<size_t>(i)] == y[static_cast<size_t>(i)];
      const double acc = static_cast<double>(correct) / l;
      if (acc > best_acc + 1e-12) {
        best_acc = acc;
        best_c = cval;
        best_gamma = gamma;
      }
      if (progress) progress("svm", ++done, total);
    }
  }
  fill(best_gamma);
  param.C = best_c;
  param.probability = 1;
  std::srand(static_cast<unsigned>(config.seed));
  svm_model* trained = svm_train(&prob, &param);
  m.gamma = best_gamma;
  m.c = best_c;
  m.nr_class = trained->nr_class;
  m.labels.assign(trained->label, trained->label + trained->nr_class);
  m.n_sv.assign(trained->nSV, trained->nSV + trained->nr_class);
  const int pairs = trained->nr_class * (trained->nr_class - 1) / 2;
  m.rho.assign(trained->rho, trained->rho + pairs);
  m.prob_a.assign(trained->probA, trained->probA + pairs);
  m.prob_b.assign(trained->probB, trained->probB + pairs);
  m.sv_coef.assign(static_cast<size_t>(trained->nr_class - 1), {});
  for (int k = 0; k < trained->nr_class - 1; ++k) m.sv_coef[static_cast<size_t>(k)].assign(trained->sv_coef[k], trained->sv_coef[k] + trained->l);
  for (int i = 0; i < trained->l; ++i) m.sv_hist.push_back(hist[static_cast<size_t>(trained->sv_indices[i] - 1)]);
  svm_free_and_destroy_model(&trained);
  m.BuildModel();
  TrainingSummary& s = m.summary;
  s.images_per_class = per_class;
  s.vocabulary_words = m.vocabulary.size();
  s.kernel = config.kernel;
  s.c = best_c;
  s.gamma = best_gamma;
  s.cv_accuracy = best_acc;
  s.support_vectors = static_cast<int>(m.sv_hist.size());
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<double> PlaceClassifier::Probabilities(const std::vector<float>& h) const {
  const Impl& m = *impl_;
  const int l = static_cast<int>(m.sv_hist.size());
  const int K = m.vocabulary.size() * (PyramidGridOf(m.config).cells() + 1);
  if (static_cast<int>(h.size()) != K) throw std::invalid_argument("histogram size differs from the model's");
  std::vector<svm_node> x(static_cast<size_t>(l) + 2);
  x[0] = {0, 0.0};
  std::vector<double> bases;
  KernelBases(m.config.kernel, Sparse(h), m.sv_bin_major, m.sv_totals, &bases);
  for (int i = 0; i < l; ++i) x[static_cast<size_t>(i) + 1] = {i + 1, KernelValue(m.config.kernel, bases[static_cast<size_t>(i)], m.gamma)};
  x[static_cast<size_t>(l) + 1] = {-1, 0.0};
  std::vector<double> p(static_cast<size_t>(m.nr_class));
  svm_predict_probability(&m.model, x.data(), p.data());
  std::vector<double> out(m.classes.size(), 0.0);
  for (int k = 0; k < m.nr_class; ++k) out[static_cast<size_t>(m.labels[static_cast<size_t>(k)])] = p[static_cast<size_t>(k)];
  double sum = 0;
  for (const double v : out) sum += v;
  if (sum > 0) {
    for (double& v : out) v /= sum;
  }
  return out;
}

Classification PlaceClassifier::ClassifyFeatures(const ImageFeatures& f) const {
  const Impl& m = *impl_;
  Classification c;
  c.keypoints = static_cast<int>(f.size());
  c.probabilities.assign(m.classes.size(), 0.0);
  if (c.keypoints < m.config.min_keypoints || f.descriptors.empty()) {
    // Too little to go on: hard to classify, said so, not guessed.
    c.reason = f.image_width < 16 || f.image_height < 16 ? "image too small or empty"
                                                         : "too few keypoints (" + std::to_string(c.keypoints) + ")";
    const auto it = std::find(m.classes.begin(), m.classes.end(), m.config.htc_class);
    if (it != m.classes.end()) {
      c.class_index = static_cast<int>(it - m.classes.begin());
      c.probabilities[static_cast<size_t>(c.class_index)] = 1.0;
      c.label = *it;
    } else {
      for (double& p : c.probabilities) p = 1.0 / static_cast<double>(m.classes.size());
      c.label = m.config.htc_class;
    }
    return c;
  }
  c.probabilities = Probabilities(ImageHistogram(m.vocabulary, f, PyramidGridOf(m.config)));
  c.class_index = static_cast<int>(std::max_element(c.probabilities.begin(), c.probabilities.end()) - c.probabilities.begin());
  c.label = m.classes[static_cast<size_t>(c.class_index)];
  return c;
}

Classification PlaceClassifier::Classify(const robot::Image& image) const {
  return ClassifyFeatures(ExtractFeatures(image, impl_->config.features));
}

void PlaceClassifier::Save(const std::string& path) const {
  const Impl& m = *impl_;
  nlohmann::json h;
  h["format"] = "semex place classifier";
  h["classes"] = m.classes;
  const ClassifierConfig& c = m.config;
  h["features"] = {{"type", c.features.type}, {"max_features", c.features.max_features},
                   {"sift_contrast", c.features.sift_contrast}, {"akaze_threshold", c.features.akaze_threshold},
                   {"dense_step", c.features.dense_step}};
  h["vocabulary"] = {{"words", m.vocabulary.size()}, {"dims", m.vocabulary.dims()},
                     {"normalization", m.vocabulary.normalization()}, {"tf_idf", m.vocabulary.tf_idf()},
                     {"seed", c.vocabulary.seed}, {"iterations", c.vocabulary.iterations}};
  h["svm"] = {{"kernel", c.kernel}, {"spatial_pyramid", c.spatial_pyramid}, {"pyramid_rows", c.pyramid_rows},
              {"pyramid_columns", c.pyramid_columns}, {"C", m.c}, {"gamma", m.gamma}, {"nr_class", m.nr_class}, {"labels", m.labels},
              {"n_sv", m.n_sv}, {"rho", m.rho}, {"prob_a", m.prob_a}, {"prob_b", m.prob_b},
              {"support_vectors", m.sv_hist.size()}};
  h["classifier"] = {{"min_keypoints", c.min_keypoints}, {"htc_class", c.htc_class}, {"cv_folds", c.cv_folds}, {"seed", c.seed},
                     {"class_weights", c.class_weights}};
  const TrainingSummary& s = m.summary;
  h["training"] = {{"images_per_class", s.images_per_class}, {"cv_accuracy", s.cv_accuracy}, {"seconds", s.seconds},
                   {"worlds", s.worlds}, {"dataset_seed", s.dataset_seed}};
  const std::string header = h.dump();
  std::string payload;
  const std::uint64_t hl = header.size();
  payload.append(reinterpret_cast<const char*>(&hl), sizeof(hl));
  payload += header;
  const RowMatrixXf& centers = m.vocabulary.centers();
  PutBlob(&payload, centers.data(), static_cast<size_t>(centers.size()));
  PutBlob(&payload, m.vocabulary.idf().data(), m.vocabulary.idf().size());
  std::vector<float> hist;
  for (const auto& r : m.sv_hist) hist.insert(hist.end(), r.begin(), r.end());
  PutBlob(&payload, hist.data(), hist.size());
  std::vector<double> coef;
  for (const auto& r : m.sv_coef) coef.insert(coef.end(), r.begin(), r.end());
  PutBlob(&payload, coef.data(), coef.size());
  std::string file(kMagic, sizeof(kMagic));
  const std::uint32_t version = kModelVersion;
  const std::uint64_t size = payload.size();
  const std::uint32_t crc = static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(payload.data()), static_cast<uInt>(payload.size())));
  file.append(reinterpret_cast<const char*>(&version), sizeof(version));
  file.append(reinterpret_cast<const char*>(&size), sizeof(size));
  file.append(reinterpret_cast<const char*>(&crc), sizeof(crc));
  file += payload;
  WriteFileAtomic(path, file);
}

PlaceClassifier PlaceClassifier::Load(const std::string& path) {
  // One read into one buffer, blocks copied once from it to where they live: the default
  // model is 59 MB, and copying it five times (stream, string, payload, blob, rows) took a
  // second and 340 MB at every semex start.
  std::string data;
  {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error(path, "", "is a directory, not a model file");
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw Error(path, "", "cannot open model file");
    const std::streamoff end = in.tellg();
    if (end < 0) throw Error(path, "", "cannot read model file");
    data.resize(static_cast<size_t>(end));
    in.seekg(0);
    if (!in.read(data.data(), end)) throw Error(path, "", "cannot read model file");
  }
  return Parse(data, path);
}

PlaceClassifier PlaceClassifier::Parse(const std::string& data, const std::string& path) {
  const size_t head = sizeof(kMagic) + 4 + 8 + 4;
  if (data.size() < head || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    throw Error(path, "", "not a semex model file (bad magic)");
  }
  std::uint32_t version = 0, crc = 0;
  std::uint64_t size = 0;
  std::memcpy(&version, data.data() + 8, 4);
  std::memcpy(&size, data.data() + 12, 8);
  std::memcpy(&crc, data.data() + 20, 4);
  if (version != kModelVersion) {
    throw Error(path, "version", "model format version " + std::to_string(version) + ", this semex reads " + std::to_string(kModelVersion) + ": retrain with `semex train`");
  }
  if (data.size() - head != size) throw Error(path, "", "truncated model file (" + std::to_string(data.size() - head) + " of " + std::to_string(size) + " bytes)");
  const std::string_view payload = std::string_view(data).substr(head);
  if (static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(payload.data()), static_cast<uInt>(payload.size()))) != crc) {
    throw Error(path, "", "corrupt model file (checksum mismatch)");
  }
  PlaceClassifier out;
  Impl& m = *out.impl_;
  try {
    size_t pos = 0;
    std::uint64_t hl = 0;
    if (payload.size() < sizeof(hl)) throw Error(path, "header", "truncated");
    std::memcpy(&hl, payload.data(), sizeof(hl));
    pos += sizeof(hl);
    if (hl > payload.size() - pos) throw Error(path, "header", "truncated");
    const nlohmann::json h = nlohmann::json::parse(payload.substr(pos, hl));
    pos += hl;
    m.classes = h.at("classes").get<std::vector<std::string>>();
    ClassifierConfig& c = m.config;
    c.features.type = h.at("features").at("type").get<std::string>();
    c.features.max_features = h.at("features").at("max_features").get<int>();
    c.features.sift_contrast = h.at("features").at("sift_contrast").get<double>();
    c.features.akaze_threshold = h.at("features").at("akaze_threshold").get<double>();
    c.features.dense_step = h.at("features").value("dense_step", 0);  // absent in older files: none
    CheckFeatureConfig(c.features);
    const int words = h.at("vocabulary").at("words").get<int>(), dims = h.at("vocabulary").at("dims").get<int>();
    c.vocabulary.words = words;
    c.vocabulary.normalization = h.at("vocabulary").at("normalization").get<std::string>();
    c.vocabulary.tf_idf = h.at("vocabulary").at("tf_idf").get<bool>();
    c.vocabulary.seed = h.at("vocabulary").at("seed").get<std::uint64_t>();
    c.vocabulary.iterations = h.at("vocabulary").at("iterations").get<int>();
    const nlohmann::json& sv = h.at("svm");
    c.kernel = sv.at("kernel").get<std::string>();
    c.spatial_pyramid = sv.at("spatial_pyramid").get<bool>();
    c.pyramid_rows = sv.value("pyramid_rows", 2);
    c.pyramid_columns = sv.value("pyramid_columns", 3);
    CheckPyramidGrid(c);  // a bad grid is a "bad model" Error below
    const size_t hist_dims = static_cast<size_t>(words) * (PyramidGridOf(c).cells() + 1);
    m.c = sv.at("C").get<double>();
    m.gamma = sv.at("gamma").get<double>();
    m.nr_class = sv.at("nr_class").get<int>();
    m.labels = sv.at("labels").get<std::vector<int>>();
    m.n_sv = sv.at("n_sv").get<std::vector<int>>();
    m.rho = sv.at("rho").get<std::vector<double>>();
    m.prob_a = sv.at("prob_a").get<std::vector<double>>();
    m.prob_b = sv.at("prob_b").get<std::vector<double>>();
    const size_t l = sv.at("support_vectors").get<size_t>();
    c.min_keypoints = h.at("classifier").at("min_keypoints").get<int>();
    c.htc_class = h.at("classifier").at("htc_class").get<std::string>();
    c.cv_folds = h.at("classifier").at("cv_folds").get<int>();
    c.seed = h.at("classifier").at("seed").get<std::uint64_t>();
    c.class_weights = h.at("classifier").value("class_weights", std::map<std::string, double>{});
    const nlohmann::json& t = h.at("training");
    m.summary.images_per_class = t.at("images_per_class").get<std::vector<int>>();
    m.summary.cv_accuracy = t.at("cv_accuracy").get<double>();
    m.summary.seconds = t.at("seconds").get<double>();
    m.summary.worlds = t.at("worlds").get<std::vector<std::string>>();
    m.summary.dataset_seed = t.at("dataset_seed").get<std::uint64_t>();
    m.summary.kernel = c.kernel;
    m.summary.c = m.c;
    m.summary.gamma = m.gamma;
    m.summary.vocabulary_words = words;
    m.summary.support_vectors = static_cast<int>(l);
    const int pairs = m.nr_class * (m.nr_class - 1) / 2;
    if (m.classes.size() < 2 || m.nr_class < 2 || m.nr_class > static_cast<int>(m.classes.size()) ||
        static_cast<int>(m.labels.size()) != m.nr_class || static_cast<int>(m.n_sv.size()) != m.nr_class ||
        static_cast<int>(m.rho.size()) != pairs || static_cast<int>(m.prob_a.size()) != pairs ||
        static_cast<int>(m.prob_b.size()) != pairs || words < 2 || dims < 1) {
      throw Error(path, "svm", "inconsistent model header");
    }
    size_t nsv = 0;
    for (const int n : m.n_sv) nsv += static_cast<size_t>(std::max(0, n));
    if (nsv != l) throw Error(path, "svm", "support vector counts do not add up");
    for (const int lab : m.labels) {
      if (lab < 0 || lab >= static_cast<int>(m.classes.size())) throw Error(path, "svm.labels", "label out of range");
    }
    CheckConfig(c);
    std::vector<float> centers = GetBlob<float>(payload, &pos, static_cast<size_t>(words) * dims, path, "vocabulary");
    std::vector<float> idf = GetBlob<float>(payload, &pos, static_cast<size_t>(words), path, "idf");
    const char* hist = BlobAt<float>(payload, &pos, l * hist_dims, path, "support vectors");
    std::vector<double> coef = GetBlob<double>(payload, &pos, static_cast<size_t>(m.nr_class - 1) * l, path, "coefficients");
    RowMatrixXf C = Eigen::Map<RowMatrixXf>(centers.data(), words, dims);
    m.vocabulary = Vocabulary::FromParts(std::move(C), std::move(idf), c.vocabulary.normalization, c.vocabulary.tf_idf);
    m.sv_hist.assign(l, std::vector<float>(hist_dims));
    for (size_t i = 0; i < l; ++i) std::memcpy(m.sv_hist[i].data(), hist + i * hist_dims * sizeof(float), hist_dims * sizeof(float));
    for (int k = 0; k < m.nr_class - 1; ++k) {
      m.sv_coef.emplace_back(coef.begin() + static_cast<long>(k * l), coef.begin() + static_cast<long>((k + 1) * l));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(path, "header", std::string("bad model header: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw Error(path, "", std::string("bad model: ") + e.what());
  }
  m.BuildModel();
  return out;
}

}  // namespace semex::perception
