
wmsim_test(eval_metrics_test metrics_test.cpp LIBS wmsim_eval)
wmsim_test(eval_statistics_test statistics_test.cpp LIBS wmsim_eval)
wmsim_test(eval_samples_test samples_test.cpp LIBS wmsim_eval)
wmsim_test(eval_sketch_test sketch_test.cpp LIBS wmsim_eval)
wmsim_test(eval_evaluator_test evaluator_test.cpp LIBS wmsim_eval)
wmsim_test(eval_consistency_test consistency_test.cpp LIBS wmsim_eval wmsim_estimators)
wmsim_test(eval_gospa_test gospa_test.cpp LIBS wmsim_eval wmsim_estimators)
