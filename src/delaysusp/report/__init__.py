"""The report of the paper's study (:mod:`delaysusp.studies.paper`), written as files.

* :mod:`.tables`: every table, shown rounded and written as CSV;
* :mod:`.prose`: the explanatory text, section by section, as :mod:`.blocks`;
* :mod:`.html` and :mod:`.markdown`: the two renderings of the same blocks;
* :mod:`.figures`: the PNG figures (matplotlib);
* :mod:`.writer`: the report's files, results.json and the CSV files;
* :mod:`.directory`: which directory may be replaced, the swap into place,
  and the recovery of what a killed run left;
* :mod:`.worker`: the helper process that computes the spectrograms and draws
  half the figures beside the study when a core is free.
"""
