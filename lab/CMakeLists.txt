# hapto::lab: the research bench beside the engine: the paper's evaluation experiments and
# device report, the virtual-wall passivity bench, the touch probe, and the plots (cairo:
# PNG and SVG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
hapto_library(lab
  src/eval_force.cpp
  src/eval_gravity.cpp
  src/eval_rig.cpp
  src/palpation.cpp
  src/palpation_files.cpp
  src/passivity_device.cpp
  src/passivity_exact.cpp
  src/passivity_ideal.cpp
  src/passivity_model.cpp
  src/passivity_motion.cpp
  src/passivity_one_dof.cpp
  src/passivity_search.cpp
  src/passivity_sim.cpp
  src/passivity_sweep.cpp
  src/plot.cpp
  src/plot_map.cpp
  src/report.cpp
  src/touch_probe.cpp)
target_link_libraries(hapto_lab PUBLIC hapto::engine hapto::device hapto::png
                                PRIVATE PkgConfig::CAIRO)
