# UniEdge (docs/models.md "UniEdge"): the patch graph, GATv2, the fusion GCN and the per-agent
# transformer. The op graph for the generator (src/family.cpp) is not written yet: until it is, the
# family has its spec reader, float reference and their tests, and the generator does not offer it.
trajmicro_model_family(uniedge
  MODELS uniedge
  RUNTIME runtime                                 # nodes.hpp: goal-relative motion, node features
  HOST_SOURCES src/spec.cpp src/reference.cpp     # spec and weights reader, float reference
  TESTS tests/reference_test.cpp)                 # the float reference against the PyTorch goldens
