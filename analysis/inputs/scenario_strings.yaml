# Written by build_corpus.py; see its docstring.
- id: string.0
  category: string_path
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{prompt: ''''}'
  stderr_has: prompt
  files: &id001
    afile.txt: 'not a folder

      '
    mine/notes.txt: 'my own notes

      '
- id: string.1
  category: string_path
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{prompt: ''   ''}'
  stderr_has: prompt
  files: *id001
- id: string.2
  category: string_path
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{prompt: ''show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show the kitchen show
    the kitchen show the kitchen show the kitchen show the kitchen ''}'
  stderr_has: prompt
  files: *id001
- id: string.3
  category: string_path
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{prompt: "the kitchen\0and more"}'
  stderr_has: prompt
  files: *id001
- id: string.4
  category: string_path
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{prompt: ''asdkjh qwpoeiru zxmcnb''}'
  stderr_has: prompt
  files: *id001
- id: string.5
  category: string_path
  expect_exit: 2
  argv:
  - retrieval-heatmap
  - --description
  - a sofa
  - --frames
  - '5'
  - --out
  - '{dir}/heat.png'
  - --scenario_text
  - '{prompt: ''我想看厨房''}'
  stderr_has: prompt
  files: *id001
- id: string.6
  category: string_path
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{output_dir: ''''}'
  stderr_has: output_dir
  files: *id001
- id: string.7
  category: string_path
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '{output_dir: ''.''}'
  stderr_has: output_dir
  files: *id001
- id: string.8
  category: string_path
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{output_dir: ''/''}'
  stderr_has: output_dir
  files: *id001
- id: string.9
  category: string_path
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{output_dir: ''..''}'
  stderr_has: output_dir
  files: *id001
- id: string.10
  category: string_path
  expect_exit: 2
  argv:
  - show
  - --seconds
  - '0'
  - --scenario_text
  - '{output_dir: ''{dir}/afile.txt''}'
  stderr_has: output_dir
  files: *id001
- id: string.11
  category: string_path
  expect_exit: 2
  argv:
  - refine
  - --pose
  - 2.0,2.0,1.5,0
  - --description
  - the sofa
  - --scenario_text
  - '{output_dir: ''{dir}/afile.txt/sub''}'
  stderr_has: output_dir
  files: *id001
- id: string.12
  category: string_path
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{output_dir: ''{dir}/mine''}'
  stderr_has: output_dir
  files: *id001
- id: string.13
  category: string_path
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{output_dir: ''/proc/acdc_out''}'
  stderr_has: output_dir
  files: *id001
- id: string.14
  category: string_path
  expect_exit: 2
  argv:
  - plan-tour
  - --auto
  - '3'
  - --out_dir
  - '{dir}/plans'
  - --scenario_text
  - '{director: {chat_model: "mmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmm"}}'
  stderr_has: chat_model
  files: *id001
