cfmpc_add_test(test_spatial_so3 test_so3.cpp)
