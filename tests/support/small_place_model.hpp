#pragma once
// The small place classifier the explorer's tests drive with: trained in seconds on 150
// rendered views each of l-office and small-house (300 words, one SVM setting).

#include "semex/eval/place_eval.hpp"
#include "semex/world/load.hpp"

namespace semex::testing {

/// `swap_lab_and_corridor`: a model that takes corridors for labs and labs for corridors.
inline perception::PlaceClassifier SmallPlaceModel(bool swap_lab_and_corridor = false) {
  const world::World a = world::LoadWorld("l-office"), b = world::LoadWorld("small-house");
  eval::PlaceDatasetConfig dc;
  if (swap_lab_and_corridor) {
    for (auto& [label, cls] : dc.class_of_label) cls = "LAB";
    dc.default_class = "CORRIDOR";
  }
  dc.views_per_world = 150;
  dc.seed = 3;
  perception::ClassifierConfig cc;
  cc.vocabulary.words = 300;
  cc.c_grid = {10.0};
  cc.gamma_grid = {1.0};
  return eval::TrainOnViews(eval::GeneratePlaceDataset({&a, &b}, dc), dc, cc);
}

}  // namespace semex::testing
