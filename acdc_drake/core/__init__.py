"""The lowest layer, imported by every stage and importing none: errors,
outputs, progress lines, command-line argument checks, the chat endpoint, and
the types that pass between stages (waypoints, shots, the vehicle)."""
