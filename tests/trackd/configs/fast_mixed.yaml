# expect: fast_mixed.yaml:4: key 'sources': a replay as fast as possible
sources:
  - {name: a, type: can, interface: can0}
  - {name: r, type: replay, path: ../captures/sensniff.trkcap}
