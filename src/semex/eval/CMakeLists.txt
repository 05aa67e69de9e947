semex_add_module(eval
  SOURCES gap_eval.cpp place_dataset.cpp place_eval.cpp localize_eval.cpp similarity_eval.cpp exploration_bound.cpp loop_baselines.cpp
          exploration_eval.cpp construct_eval.cpp segmentation_eval.cpp
  DEPS semex::sim semex::perception semex::map semex::localize
  PRIVATE_DEPS TBB::tbb)
