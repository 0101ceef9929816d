# expect: sensniff.trkcap: capture source 'ap11' has the name of a configured source
sources:
  - {name: ap11, type: can, interface: can0}
  - {name: r, type: replay, path: ../captures/sensniff.trkcap, speed: real}
