# expect: body_model.yaml:3: key 'tracker.body_model': expected none, ou or table
sources: [{name: a, type: can, interface: can0}]
tracker: {body_model: magic}
