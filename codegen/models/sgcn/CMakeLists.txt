# SGCN and Multiclass-SGCN (docs/models.md "SGCN and Multiclass-SGCN"): one graph, two switches.
trajmicro_model_family(sgcn
  MODELS sgcn multiclass-sgcn
  RUNTIME runtime                                 # features.hpp: the model input V of a scene
  HOST_SOURCES src/spec.cpp src/reference.cpp     # spec and weights reader, float reference
  CODEGEN_SOURCES src/family.cpp                  # the op graph
  TESTS tests/reference_test.cpp)                 # the float reference against the PyTorch goldens
