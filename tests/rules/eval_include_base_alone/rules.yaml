version: 1
include: base.yaml
