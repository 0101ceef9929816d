# expect: more than memory_max 64 MiB: lower unknown_tags.max
sources: [{name: a, type: stdin, adapter: sensniff, ap: 1}]
unknown_tags: {track: true, max: 100000}
memory_max: 64
