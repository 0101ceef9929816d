# expect: no-such.trkcap
sources: [{name: r, type: replay, path: no-such.trkcap}]
