cfmpc_add_test(test_spatial_so3 test_so3.cpp)
# OriginInertia::of in scalars against its Eigen form, bit for bit.
cfmpc_add_test(test_spatial_inertia test_inertia.cpp)
