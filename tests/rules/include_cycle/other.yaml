version: 1
include: rules.yaml
