#!/usr/bin/env python3
"""scripts/results-markdown.py on a small hand-made `eval` report (issue 21.7): where the regression
baseline beats the diffusion model, its adherence is compared with the full model's on the same
reference (the GT subtitles both were given), not with the Sing-CoT row's adherence to its own
subtitles. Exit 0 when every check holds."""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

script = Path(__file__).resolve().parents[2] / "scripts" / "results-markdown.py"


def metrics(lve, adherence):
    return {"lve_mm": lve, "fve_mm": lve / 4, "snd": lve / 40, "freeze_rate_percent": 80.0, "gt_freeze_rate_percent": 60.0,
            "fdd_paper": 50.0, "fid_fm": 0.1,
            "adherence": {"mean_f1": adherence, **{r: {"f1": adherence} for r in ("eyebrows", "eyes", "mouth", "neck")}}}


with tempfile.TemporaryDirectory() as tmp:
    results = Path(tmp)
    rows = [("mean GT (static)", metrics(6.0, 0.0)),
            ("Think2Sing, GT subtitles", metrics(4.0, 0.711)),
            ("Think2Sing, Sing-CoT subtitles (offline)", metrics(4.2, 0.222)),
            ("regression baseline (FaceFormer-style)", metrics(3.0, 0.333))]
    (results / "metrics.json").write_text(json.dumps(
        {"clips": ["a", "b"], "seed": 0, "guidance": 1.5, "rows": [{"name": n, "metrics": m} for n, m in rows]}))
    (results / "metrics.md").write_text("# Evaluation\n\n| method |\n")
    (results / "retrieval.md").write_text("| retrieval |\n")
    out = subprocess.run([sys.executable, str(script), str(results), "10"], capture_output=True, text=True, check=True).stdout
    line = next((l for l in out.splitlines() if "regression baseline beats" in l), "")
    ok = "0.333 vs full 0.711" in line and "0.222" not in line
    print("ok" if ok else "FAIL: " + (line or "no regression paragraph in:\n" + out))
    sys.exit(0 if ok else 1)
