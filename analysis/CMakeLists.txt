# Analysis of logs: metrics, figures (gnuplot) and studies (many runs -> report).
# Depends on the engine only; knows no block type. slurm.* runs the SLURM commands
# (sbatch, scontrol, scancel) for a study on a cluster; nothing else knows SLURM.
add_library(aidrive_analysis metrics.cpp plot.cpp run_record.cpp slurm.cpp stability.cpp study.cpp
            study_slurm.cpp)
target_compile_options(aidrive_analysis PRIVATE ${AIDRIVE_WARNINGS})
aidrive_precompile(aidrive_analysis)
target_link_libraries(aidrive_analysis PUBLIC aidrive_engine aidrive_version PRIVATE yaml-cpp Threads::Threads)

# aidrive fit: a diagram's parameters from recordings, by Ceres' nonlinear least squares.
if(Ceres_FOUND)
  add_library(aidrive_fit fit.cpp fit_data.cpp fit_model.cpp fit_report.cpp fit_spec.cpp)
  target_compile_options(aidrive_fit PRIVATE ${AIDRIVE_WARNINGS})
  target_link_libraries(aidrive_fit PUBLIC aidrive_analysis PRIVATE Ceres::ceres yaml-cpp
                        Threads::Threads)
endif()
# `aidrive tune`: studies driven by NLopt (docs/tuning-auto.md). Consumers see
# AIDRIVE_WITH_TUNE when it is built.
if(AIDRIVE_WITH_TUNE)
  add_library(aidrive_tune tune_file.cpp tune_eval.cpp tune_journal.cpp tune_optimise.cpp
              tune_report.cpp)
  target_compile_options(aidrive_tune PRIVATE ${AIDRIVE_WARNINGS})
  target_compile_definitions(aidrive_tune PUBLIC AIDRIVE_WITH_TUNE=1)
  target_link_libraries(aidrive_tune PUBLIC aidrive_analysis PRIVATE NLopt::nlopt yaml-cpp
                        Threads::Threads)
endif()
