# Continuous beliefs: a layer with this include has no `rate`, so its state is
# integrated by the diagram's solver together with the plant. See loop_500hz.yaml.
{}
