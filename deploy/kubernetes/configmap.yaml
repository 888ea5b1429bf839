# What one render is: the scene, the folder of its parts on the shared volume, the passes of
# the whole run and the number of tasks they are split into. Both Jobs read it.
# TASKS must equal the render Job's `completions` (run.sh checks); a mismatch could not go
# unnoticed anyway: the merge would refuse the parts, naming the passes missing.
apiVersion: v1
kind: ConfigMap
metadata:
  name: caustic-run
  labels:
    app.kubernetes.io/name: caustic
data:
  # A built-in scene's name, a scene in the image (/usr/share/caustic/scenes/NAME.toml) or a
  # file on the shared volume (/parts/scenes/...).
  SCENE: seed-spheres-pbr
  # The folder of this render's parts under /parts: one folder per render.
  RUN: run-1
  PASSES: "64"
  TASKS: "4"
