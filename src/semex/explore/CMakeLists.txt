semex_add_module(explore SOURCES explorer.cpp context.cpp gap_book.cpp motion.cpp navigator.cpp tr_book.cpp
  paper_policy.cpp room_strategy.cpp corridor_strategy.cpp frontier_search.cpp gap_verification.cpp loop_closure.cpp
  crossing.cpp frontier_explorer.cpp v2_policy.cpp v2_verification.cpp view_check.cpp
  DEPS semex::robot semex::perception semex::map semex::grid semex::slam
  PRIVATE_DEPS opencv_core)
