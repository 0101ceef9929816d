# expect: no_sources.yaml:2: key 'sources': required key missing
entities: []
