# expect: replay.yaml:1:
sources: [{name: r, type: replay, path: ../replay.yaml}]
