# Crane frames as point sets for scripts/point-set-check.sh: faces dropped, vertex order
# shuffled, half the points removed (a fixed seed per frame), written as .xyz; the mesh
# frames are linked beside them. The kept vertex indices go to index/ (evaluation only).
#   make_points.py DATA_DIR WORK_DIR FRAME...
import os
import random
import sys

data, work = sys.argv[1], sys.argv[2]
for d in ("mesh", "points", "index"):
    os.makedirs(os.path.join(work, d), exist_ok=True)
for f in map(int, sys.argv[3:]):
    name = "mesh_%04d" % f
    obj = os.path.abspath(os.path.join(data, name + ".obj"))
    V = [l.split()[1:4] for l in open(obj) if l.startswith("v ")]
    rng = random.Random(1000 + f)
    idx = list(range(len(V)))
    rng.shuffle(idx)
    idx = idx[: len(idx) // 2]
    with open(os.path.join(work, "points", name + ".xyz"), "w") as out:
        out.writelines(" ".join(V[i]) + "\n" for i in idx)
    with open(os.path.join(work, "index", name + ".index"), "w") as out:
        out.writelines("%d\n" % i for i in idx)
    link = os.path.join(work, "mesh", name + ".obj")
    if not os.path.exists(link):
        os.symlink(obj, link)
