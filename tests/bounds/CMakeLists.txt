fbv_add_test(rounding_self_test SOURCES rounding_self_test.cc DEPS fbv::bounds)
