# The thesis' controller loop (ch. 6.2.1): a layer with this include is discrete and
# updates its beliefs and actions by forward Euler at 500 Hz while the plant stays
# continuous. Swap it for loop_continuous.yaml to integrate the layer with the plant:
#   --set top.include=tuning/loop_continuous.yaml --set bottom.include=tuning/loop_continuous.yaml
rate: 500
