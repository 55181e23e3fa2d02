# Written by build_corpus.py; see its docstring.
- id: needs_scan.prompt.0
  category: prompt_subjects
  expect_exit: 2
  needs_scan: true
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{prompt: ''Film the swimming pool and the sauna'', visualization: {meshcat: false}}'
  stderr_has: prompt
- id: needs_scan.prompt.1
  category: prompt_subjects
  expect_exit: 2
  needs_scan: true
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{prompt: ''Show me the garage and the wine cellar'', visualization: {meshcat: false}}'
  stderr_has: prompt
- id: needs_scan.prompt.2
  category: prompt_subjects
  expect_exit: 2
  needs_scan: true
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{prompt: ''A close look at the grand piano in the ballroom'', visualization: {meshcat: false}}'
  stderr_has: prompt
