# Host-side plant and SIL tools (issues: plant, main job). Nothing here is built for the target.
