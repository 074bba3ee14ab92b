# Compares two `bsc rig` results frame by frame: mean distance between their joints / body
# height (the source's vertical extent), and each rig's skinning RMSE, bone-length CV and
# inside rate on the true frames (`bsc eval-rig --truth`).
#   compare.py BSC RIG_A RIG_B TRUTH_DIR SOURCE_OBJ
import json
import subprocess
import sys

B, a, b, truth, source = sys.argv[1:6]
def load(d):
    return json.load(open(d + "/skeletons.json"))
def ev(d):
    return json.loads(subprocess.run([B, "eval-rig", d, "--truth", truth, "--json"], capture_output=True, text=True).stdout)
A, Bs = load(a), load(b)
ys = [float(l.split()[2]) for l in open(source) if l.startswith("v ")]
height = max(ys) - min(ys)
ea, eb = ev(a), ev(b)
ds = []
for k, (fa, fb) in enumerate(zip(A["frames"], Bs["frames"])):
    pa, pb = fa["positions"], fb["positions"]
    d = sum(sum((x - y) ** 2 for x, y in zip(p, q)) ** 0.5 for p, q in zip(pa, pb)) / len(pa)
    ds.append(d / height)
    print("%-14s joints %.4f  rmse %s %.2f %%  %s %.2f %%" % (fa["file"].split("/")[-1], d / height, a.split("_")[-1],
          ea["skinning_rmse_percent_per_frame"][k], b.split("_")[-1], eb["skinning_rmse_percent_per_frame"][k]))
print("height %.3f  mean joint distance / height %.4f (max %.4f)" % (height, sum(ds) / len(ds), max(ds)))
for e, n in ((ea, a), (eb, b)):
    print("%s: cv mean %.2e max %.2e  rmse %.3f %% (worst %.2f %%)  inside %.3f" % (n, e["bone_length_cv_mean"], e["bone_length_cv_max"],
          e["skinning_rmse_percent_of_diagonal"], e["skinning_rmse_worst_frame_percent"], e["inside_rate"]))
print("rmse ratio %.2f" % (eb["skinning_rmse_percent_of_diagonal"] / ea["skinning_rmse_percent_of_diagonal"]))
