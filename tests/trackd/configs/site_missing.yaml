# expect: no-such.site: No such file
site: no-such.site
sources: [{name: a, type: can, interface: can0}]
