wmsim_test(physics_world_test world_test.cpp LIBS wmsim_physics)
