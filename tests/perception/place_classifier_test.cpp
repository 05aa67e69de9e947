#include "semex/perception/place_classifier.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numeric>

#include "semex/base/error.hpp"
#include "semex/eval/place_eval.hpp"
#include "semex/geometry/random.hpp"
#include "semex/world/load.hpp"
#include "support/eigen_testing.hpp"

namespace semex::perception {
namespace {

cv::Mat Blobs(int n, int dims, double spread, std::uint64_t seed, std::vector<Eigen::VectorXf>* centres_out = nullptr) {
  // n points around 3 well separated centres.
  Rng rng(seed);
  std::vector<Eigen::VectorXf> centres;
  for (int c = 0; c < 3; ++c) {
    Eigen::VectorXf v = Eigen::VectorXf::Zero(dims);
    v(c) = 10.0f;
    centres.push_back(v);
  }
  cv::Mat m(n, dims, CV_32F);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < dims; ++d) m.at<float>(i, d) = centres[static_cast<size_t>(i % 3)](d) + static_cast<float>(rng.Normal(0, spread));
  }
  if (centres_out) *centres_out = centres;
  return m;
}

TEST(Vocabulary, KMeansFindsSeparatedClustersAndIsDeterministic) {
  std::vector<Eigen::VectorXf> centres;
  const cv::Mat pts = Blobs(600, 8, 0.3, 5, &centres);
  VocabularyConfig c;
  c.words = 3;
  c.seed = 9;
  const Vocabulary a = Vocabulary::Train({pts}, c), b = Vocabulary::Train({pts}, c);
  EXPECT_EQ(a.centers(), b.centers());
  for (const Eigen::VectorXf& t : centres) {
    double best = 1e9;
    for (int k = 0; k < 3; ++k) best = std::min<double>(best, (a.centers().row(k).transpose() - t).norm());
    EXPECT_LT(best, 0.1);
  }
  c.seed = 10;
  const Vocabulary other = Vocabulary::Train({pts}, c);
  EXPECT_EQ(other.size(), 3);
}

TEST(Vocabulary, HistogramOfHandBuiltDescriptors) {
  RowMatrixXf centres(3, 2);
  centres << 0, 0, 10, 0, 0, 10;
  const Vocabulary v = Vocabulary::FromParts(centres, {1.f, 1.f, 1.f}, "l1", false);
  cv::Mat d = (cv::Mat_<float>(4, 2) << 0.1, 0.2, 9.5, 0.1, 9.9, -0.3, 0.2, 11.0);
  EXPECT_EQ(v.Assign(d), std::vector<int>({0, 1, 1, 2}));
  const std::vector<float> h = v.Histogram(d);
  EXPECT_FLOAT_EQ(h[0], 0.25f);
  EXPECT_FLOAT_EQ(h[1], 0.5f);
  EXPECT_FLOAT_EQ(h[2], 0.25f);
  const Vocabulary l2 = Vocabulary::FromParts(centres, {1.f, 2.f, 1.f}, "l2", true);
  const std::vector<float> g = l2.Histogram(d);  // tf-idf: (1, 4, 1) / sqrt(18)
  EXPECT_NEAR(g[1], 4.0 / std::sqrt(18.0), 1e-6);
  EXPECT_EQ(v.Histogram(cv::Mat()), std::vector<float>(3, 0.f));
  EXPECT_THROW(v.Assign(cv::Mat::zeros(2, 5, CV_32F)), std::invalid_argument);
}

TEST(Features, EmptyTinyAndFlatImagesGiveNoFeatures) {
  FeatureConfig c;
  EXPECT_EQ(ExtractFeatures(robot::Image{}, c).size(), 0u);
  robot::Image tiny;
  tiny.width = tiny.height = 1;
  tiny.rgb = {1, 2, 3};
  EXPECT_EQ(ExtractFeatures(tiny, c).size(), 0u);
  robot::Image flat;
  flat.width = 320;
  flat.height = 240;
  flat.rgb.assign(320 * 240 * 3, 128);
  EXPECT_EQ(ExtractFeatures(flat, c).size(), 0u);
  c.type = "surf";
  EXPECT_THROW(ExtractFeatures(flat, c), std::invalid_argument);
}

TEST(Features, DenseGridCoversTheImageAndStaysOutOfMatching) {
  robot::Image img;
  img.width = 320;
  img.height = 240;
  img.rgb.resize(320 * 240 * 3);
  Rng rng(4);
  for (auto& b : img.rgb) b = static_cast<std::uint8_t>(rng.UniformInt(0, 255));
  FeatureConfig c;
  const ImageFeatures plain = ExtractFeatures(img, c);
  EXPECT_TRUE(plain.grid_points.empty());
  c.dense_step = 16;
  const ImageFeatures f = ExtractFeatures(img, c);
  // The detected keypoints and their descriptors are the same with or without a grid (what
  // lets eval-loops leave the grid out); the grid is 19 x 14 points.
  ASSERT_EQ(f.size(), plain.size());
  ASSERT_GT(f.size(), 0u);
  for (size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f.keypoints[i].pt, plain.keypoints[i].pt);
    EXPECT_EQ(f.keypoints[i].octave, plain.keypoints[i].octave);
  }
  EXPECT_EQ(cv::norm(f.descriptors, plain.descriptors, cv::NORM_INF), 0.0);
  ASSERT_EQ(f.grid_points.size(), 19u * 14u);
  EXPECT_EQ(f.grid_descriptors.rows, 19 * 14);
  EXPECT_EQ(f.grid_descriptors.cols, 128);
  for (const cv::Point2f& p : f.grid_points) {
    EXPECT_GE(p.x, 16.f);
    EXPECT_LE(p.x, 304.f);
    EXPECT_LE(p.y, 224.f);
  }
  std::vector<cv::Point2f> pts;
  const cv::Mat d = BagOfWordsDescriptors(f, &pts);
  EXPECT_EQ(d.rows, static_cast<int>(f.size() + f.grid_points.size()));
  EXPECT_EQ(pts.size(), static_cast<size_t>(d.rows));
  EXPECT_EQ(pts.back(), f.grid_points.back());
  // A flat image has a grid but no keypoints: still hard to classify by rule.
  robot::Image flat = img;
  std::fill(flat.rgb.begin(), flat.rgb.end(), 128);
  EXPECT_EQ(ExtractFeatures(flat, c).size(), 0u);
  c.dense_step = 2;
  EXPECT_THROW(ExtractFeatures(img, c), std::invalid_argument);
  c.dense_step = 16;
  c.type = "orb";
  EXPECT_THROW(ExtractFeatures(img, c), std::invalid_argument);
}

TEST(ImageHistogram, PyramidGridCellsAreConcatenatedAndNormalized) {
  RowMatrixXf centres(2, 2);
  centres << 0, 0, 10, 10;
  const Vocabulary v = Vocabulary::FromParts(centres, {1.f, 1.f}, "l1", false);
  ImageFeatures f;
  f.image_width = 100;
  f.image_height = 100;
  // Word 0 in the top-left corner, word 1 twice in the bottom-right one.
  f.keypoints = {cv::KeyPoint(10, 10, 4), cv::KeyPoint(90, 90, 4), cv::KeyPoint(95, 95, 4)};
  f.descriptors = (cv::Mat_<float>(3, 2) << 0, 0, 10, 10, 10, 10);
  const std::vector<float> none = ImageHistogram(v, f, PyramidGrid{});
  ASSERT_EQ(none.size(), 2u);
  EXPECT_FLOAT_EQ(none[0], 1.f / 3);
  const std::vector<float> h = ImageHistogram(v, f, PyramidGrid{2, 2});
  ASSERT_EQ(h.size(), 2u * 5);
  EXPECT_FLOAT_EQ(h[0], 0.5f / 3);         // whole image, weight 1/2
  EXPECT_FLOAT_EQ(h[2 + 0], 1.f / 8);      // cell (0, 0): all word 0, weight 1/2 / 4 cells
  EXPECT_FLOAT_EQ(h[2 * 4 + 1], 1.f / 8);  // cell (1, 1): all word 1
  EXPECT_FLOAT_EQ(h[2 * 2 + 0] + h[2 * 2 + 1], 0.f);  // cell (0, 1) is empty
  ClassifierConfig c;
  c.spatial_pyramid = false;
  EXPECT_EQ(PyramidGridOf(c).cells(), 0);
}

// A small end-to-end train / evaluate on rendered views: far better than chance, probabilities
// that sum to one, and a model that survives a save / load round trip unchanged.
class SmallModel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    worlds_ = new std::vector<world::World>{world::LoadWorld("l-office"), world::LoadWorld("small-house")};
    std::vector<const world::World*> ptrs{&(*worlds_)[0], &(*worlds_)[1]};
    eval::PlaceDatasetConfig dc;
    dc.views_per_world = 120;
    dc.seed = 3;
    ClassifierConfig cc;
    cc.vocabulary.words = 200;
    cc.c_grid = {10.0};
    cc.gamma_grid = {1.0};
    model_ = new PlaceClassifier(eval::TrainOnViews(eval::GeneratePlaceDataset(ptrs, dc), dc, cc));
    const world::World test = world::LoadWorld("paper-floor");
    dc.seed = 101;
    test_ = new std::vector<eval::LabeledView>(eval::GeneratePlaceDataset({&test}, dc));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete test_;
    delete worlds_;
  }
  static std::vector<world::World>* worlds_;
  static PlaceClassifier* model_;
  static std::vector<eval::LabeledView>* test_;
};
std::vector<world::World>* SmallModel::worlds_ = nullptr;
PlaceClassifier* SmallModel::model_ = nullptr;
std::vector<eval::LabeledView>* SmallModel::test_ = nullptr;

TEST_F(SmallModel, BeatsChanceByAWideMargin) {
  const eval::ClassifierEvalReport r = eval::EvaluateClassifier(*model_, *test_);
  EXPECT_GT(r.overall_accuracy, 0.6);  // chance with 4 classes is at most ~0.35 here
  EXPECT_GT(r.lab_vs_corridor_accuracy, 0.85);
  EXPECT_LT(r.brier, 0.6);
}

TEST_F(SmallModel, ProbabilitiesSumToOne) {
  for (size_t i = 0; i < 20; ++i) {
    const Classification c = model_->Classify((*test_)[i].image);
    EXPECT_NEAR(std::accumulate(c.probabilities.begin(), c.probabilities.end(), 0.0), 1.0, 1e-9);
    EXPECT_EQ(c.label, model_->classes()[static_cast<size_t>(c.class_index)]);
  }
}

TEST_F(SmallModel, SaveLoadRoundTripGivesIdenticalPredictions) {
  semex::testing::TempDir dir;
  model_->Save(dir / "m.semex");
  const PlaceClassifier back = PlaceClassifier::Load(dir / "m.semex");
  EXPECT_EQ(back.classes(), model_->classes());
  for (size_t i = 0; i < 15; ++i) {
    const Classification a = model_->Classify((*test_)[i].image), b = back.Classify((*test_)[i].image);
    EXPECT_EQ(a.label, b.label);
    for (size_t k = 0; k < a.probabilities.size(); ++k) EXPECT_DOUBLE_EQ(a.probabilities[k], b.probabilities[k]);
  }
  EXPECT_EQ(back.summary().worlds, model_->summary().worlds);
  EXPECT_EQ(back.config().features.dense_step, model_->config().features.dense_step);
  EXPECT_EQ(back.config().pyramid_columns, model_->config().pyramid_columns);
  EXPECT_EQ(back.config().class_weights, model_->config().class_weights);
}

TEST(DefaultModel, CacheNameIsAStableHashOfTheRecipe) {
  const std::string a = eval::DefaultModelFileName(), b = eval::DefaultModelFileName();
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.rfind("place-classifier-default-", 0), 0u) << a;
  EXPECT_EQ(a.size(), std::string("place-classifier-default-").size() + 16 + std::string(".semex").size()) << a;
}

TEST(PlaceClassifier, BadTrainingSettingsAreRejectedUpFront) {
  ClassifierConfig c;
  c.class_weights = {{"TR", -1.0}};
  EXPECT_THROW(PlaceClassifier::Train({}, {"A", "B"}, c), semex::Error);  // a number out of its range, as when a file is loaded
  c.class_weights.clear();
  c.pyramid_rows = 0;
  EXPECT_THROW(PlaceClassifier::Train({}, {"A", "B"}, c), semex::Error);  // a number out of its range, as when a file is loaded
}

TEST_F(SmallModel, CorruptTruncatedAndWrongVersionFilesAreRejected) {
  semex::testing::TempDir dir;
  model_->Save(dir / "m.semex");
  std::ifstream in(dir / "m.semex", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir / name, std::ios::binary) << content;
    return dir / name;
  };
  EXPECT_THROW(PlaceClassifier::Load(write("trunc.semex", bytes.substr(0, bytes.size() / 2))), Error);
  std::string flipped = bytes;
  flipped[bytes.size() - 100] ^= 0x5a;
  EXPECT_THROW(PlaceClassifier::Load(write("flip.semex", flipped)), Error);
  std::string version = bytes;
  version[8] = 9;
  try {
    PlaceClassifier::Load(write("ver.semex", version));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
  }
  // A well-formed file around a payload too short for its own header length: magic, version,
  // size 4, the payload's CRC-32, then 4 bytes.
  std::string tiny = bytes.substr(0, 12);
  const std::uint64_t four = 4;
  tiny.append(reinterpret_cast<const char*>(&four), sizeof(four));
  std::uint32_t crc = 0xffffffffu;  // CRC-32 (zlib's), bit by bit
  for (const unsigned char c : std::string("\x01\x02\x03\x04")) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xffffffffu;
  tiny.append(reinterpret_cast<const char*>(&crc), sizeof(crc));
  tiny += "\x01\x02\x03\x04";
  try {
    PlaceClassifier::Load(write("tiny.semex", tiny));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PlaceClassifier::Load(write("junk.semex", "hello")), Error);
  EXPECT_THROW(PlaceClassifier::Load(write("empty.semex", "")), Error);
  EXPECT_THROW(PlaceClassifier::Load(dir / "missing.semex"), Error);
}

TEST_F(SmallModel, FeaturelessImagesAreHardToClassifyWithAReason) {
  robot::Image flat;
  flat.width = 320;
  flat.height = 240;
  flat.rgb.assign(320 * 240 * 3, 90);
  const Classification c = model_->Classify(flat);
  EXPECT_EQ(c.label, "HTC");
  EXPECT_FALSE(c.reason.empty());
  EXPECT_NEAR(std::accumulate(c.probabilities.begin(), c.probabilities.end(), 0.0), 1.0, 1e-12);
  EXPECT_EQ(model_->Classify(robot::Image{}).label, "HTC");
}

}  // namespace
}  // namespace semex::perception
