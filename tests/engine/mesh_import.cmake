# mesh import: readers, cleaning figures, the robustness run over assimp's test models
hapto_test(mesh_import_tests ${CMAKE_CURRENT_LIST_DIR}/mesh_import_test.cpp
           ${CMAKE_CURRENT_LIST_DIR}/mesh_import_robustness_test.cpp
           ${CMAKE_CURRENT_LIST_DIR}/mesh_import_refs_test.cpp)
target_link_libraries(mesh_import_tests PRIVATE hapto::engine)
