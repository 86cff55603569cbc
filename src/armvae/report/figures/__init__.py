"""The study's figures, one module each: its drawing, in the style of armvae.report.plots (whose
figures are to move here one by one, docs/workflow.md "Adding a figure")."""
