#include "semex/perception/image_index.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace semex::perception {
namespace {

std::vector<std::pair<int, int>> Counts(const std::vector<int>& words, size_t vocabulary) {
  std::map<int, int> c;
  for (const int w : words) {
    if (w < 0 || static_cast<size_t>(w) >= vocabulary) throw std::invalid_argument("ImageIndex: word id out of range");
    ++c[w];
  }
  return {c.begin(), c.end()};
}

}  // namespace

int ImageIndex::Add(const std::vector<int>& words) {
  const int id = static_cast<int>(counts_.size());
  counts_.push_back(Counts(words, lists_.size()));
  for (const auto& [w, n] : counts_.back()) lists_[static_cast<size_t>(w)].push_back({id, n});
  return id;
}

void ImageIndex::Finalize() {
  const double n = std::max<size_t>(1, counts_.size());
  idf_.assign(lists_.size(), 0.0);
  for (size_t w = 0; w < lists_.size(); ++w) {
    if (!lists_[w].empty()) idf_[w] = std::log(n / static_cast<double>(lists_[w].size()));
  }
  norm_.assign(counts_.size(), 0.0);
  for (size_t i = 0; i < counts_.size(); ++i) {
    double s = 0.0;
    for (const auto& [w, c] : counts_[i]) s += std::pow(c * idf_[static_cast<size_t>(w)], 2);
    norm_[i] = std::sqrt(s);
  }
}

std::vector<std::pair<int, double>> ImageIndex::Query(const std::vector<int>& words, int k) const {
  if (norm_.size() != counts_.size()) throw std::logic_error("ImageIndex: Finalize() before Query()");
  const auto q = Counts(words, lists_.size());
  double qn = 0.0;
  for (const auto& [w, c] : q) qn += std::pow(c * idf_[static_cast<size_t>(w)], 2);
  qn = std::sqrt(qn);
  last_entries_ = 0;
  std::vector<std::pair<int, double>> out;
  if (qn <= 0.0) return out;
  std::map<int, double> score;
  for (const auto& [w, c] : q) {
    const double qw = c * idf_[static_cast<size_t>(w)];
    if (qw <= 0.0) continue;
    for (const auto& [img, n] : lists_[static_cast<size_t>(w)]) score[img] += qw * n * idf_[static_cast<size_t>(w)];
    last_entries_ += static_cast<long long>(lists_[static_cast<size_t>(w)].size());
  }
  for (const auto& [img, s] : score) {
    if (norm_[static_cast<size_t>(img)] > 0.0 && s > 0.0) out.push_back({img, s / (qn * norm_[static_cast<size_t>(img)])});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second > b.second || (a.second == b.second && a.first < b.first); });
  if (static_cast<int>(out.size()) > k) out.resize(static_cast<size_t>(std::max(0, k)));
  return out;
}

}  // namespace semex::perception
