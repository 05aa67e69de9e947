semex_add_module(eval SOURCES gap_eval.cpp DEPS semex::sim semex::perception)
