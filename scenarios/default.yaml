# Named scenarios.  Each names only what it changes from the defaults in
# acdc_drake/scenario.py; run one with
#   acdc run --scenario_file scenarios/default.yaml --scenario_name NAME
default:
  scene: cottage
  prompt: Create a drone tour that highlights the modern design of the cottage
  output_dir: outputs/default

restaurant:
  scene: restaurant
  prompt: Show the bar and how busy the dining hall can get
  output_dir: outputs/restaurant

luxury:
  scene: luxury
  prompt: Shoot a video that shows how spacious this house feels
  output_dir: outputs/luxury
