find_package(PNG REQUIRED)  # decodes the figures in plot_test and report_test
wmsim_test(study_sweep_test sweep_test.cpp LIBS wmsim_study)
wmsim_test(study_plot_test plot_test.cpp LIBS wmsim_study PNG::PNG)
wmsim_test(study_report_test report_test.cpp LIBS wmsim_study PNG::PNG)
wmsim_test(study_robustness_test robustness_test.cpp LIBS wmsim_study PNG::PNG)
wmsim_test(study_inference_test inference_test.cpp LIBS wmsim_study)
wmsim_test(study_consistency_over_runs_test consistency_over_runs_test.cpp LIBS wmsim_study)
wmsim_test(study_design_test design_test.cpp LIBS wmsim_study)
wmsim_test(study_worlds_test worlds_test.cpp LIBS wmsim_study PNG::PNG)
