# tests of core/registration
exomap_add_test(core_registration_test SOURCES registration_test.cc LIBS exomap_core)
exomap_add_test(core_registration_features_test SOURCES features_test.cc stereo_depth_test.cc
                LIBS exomap_core)
exomap_add_test(core_registration_euroc_test SOURCES euroc_loop_test.cc LIBS exomap_core exomap_import
  DATA_TESTS *)
exomap_add_test(core_registration_covariance_test SOURCES covariance_calibration_test.cc
                LIBS exomap_core)
