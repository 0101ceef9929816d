# expect: wrong_type.yaml:2: key 'sources': expected a list
sources: {name: a}
