"""The report's sections, one module per section of report.md: each holds
the section_<name>() that build.build_report() lists, and the helpers only it
uses. common.py has what they share (the Section itself, the failure note, the
paragraph on a missing experiment).
"""
