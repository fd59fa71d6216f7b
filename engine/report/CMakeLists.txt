# engine/report: the HTML report of a project run (index.html, plots, tables, manifest).
