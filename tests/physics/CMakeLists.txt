wmsim_test(physics_world_test world_test.cpp LIBS wmsim_physics)
wmsim_test(physics_realism_test realism_test.cpp LIBS wmsim_physics)
wmsim_test(physics_opponents_test opponents_test.cpp LIBS wmsim_physics)
wmsim_test(physics_planner_test planner_test.cpp LIBS wmsim_physics)
