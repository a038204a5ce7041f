# Nodes and nodelets: thin roscpp wrappers around the core (filled in by the node-suite work).
