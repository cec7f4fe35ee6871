"""`sphflume report`: one self-contained HTML page (and a Markdown page) of runs and
studies, with the paper's figures which they support beside the paper's numbers."""
