#!/usr/bin/env bash
# The meshes of this scene, made by our obj2mesh from our own OBJ files
# (make_objs.py): vase.rtm with its materials, gem.rtm without any.
# tests/volumes.rs checks that real obj2mesh makes the same bytes.
set -euo pipefail
cd "$(dirname "$0")"
obj2mesh="${OBJ2MESH:-obj2mesh}"
python3 make_objs.py
"$obj2mesh" -a vase.mat vase.obj vase.rtm
"$obj2mesh" gem.obj gem.rtm
