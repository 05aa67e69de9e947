semex_add_module(perception
  SOURCES gaps.cpp features.cpp descriptor_distances.cpp image_matching.cpp image_index.cpp vocabulary.cpp vocabulary_tree.cpp place_classifier.cpp histogram_kernels.cpp construct_label.cpp
  DEPS semex::robot semex::base opencv_core
  PRIVATE_DEPS opencv_features2d opencv_imgproc opencv_calib3d semex_libsvm TBB::tbb ZLIB::ZLIB nlohmann_json::nlohmann_json)
