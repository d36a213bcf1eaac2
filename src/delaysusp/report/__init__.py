"""The report of the paper's study: tables, prose, HTML/markdown, figures, atomic writing."""
