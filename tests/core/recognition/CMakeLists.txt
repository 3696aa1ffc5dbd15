# tests of core/recognition
exomap_add_test(recognition_test
  SOURCES
    bow_vector_test.cc
    dbow2_yaml_test.cc
    euroc_recognition_test.cc
    keyframe_database_test.cc
    orb_features_test.cc
    vocabulary_test.cc
  LIBS exomap_core
  DATA_TESTS Dbow2YamlTest.KimeraVocabularyLoadsAsDbow2WroteIt Dbow2YamlTest.EarlyDbow3Layout*
    EurocRecognitionTest.*)
