# report: the report as documents (HTML, Markdown) from metric trees and figures; no file I/O.
exo_add_module(report SOURCES report.cpp text.cpp table2.cpp sweep_section.cpp study.cpp statistics.cpp limitations.cpp robustness.cpp baseline.cpp DEPS exo_core)
