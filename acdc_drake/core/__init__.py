"""The lowest layer, imported by every stage and importing none: errors,
outputs, progress lines, command-line argument checks, paths, the chat
endpoint, figure saving, and the types that pass between stages (the camera
convention, waypoints, the vehicle)."""
