"""The model stage: face databases in correspondence (database), the PCA + transfer-vector model
(model), and the paper's evaluation by machine observers (evaluation, evaluation_report)."""
