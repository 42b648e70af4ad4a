# report: the report as documents (HTML, Markdown) from metric trees and figures; no file I/O.
exo_add_module(report SOURCES report.cpp DEPS exo_core)
