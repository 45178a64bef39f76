# The smallest valid scene: every section takes its defaults.
format: hapticd-scene/1
