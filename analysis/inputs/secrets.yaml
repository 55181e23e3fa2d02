# Written by build_corpus.py; see its docstring.
- id: secret.0
  category: secret
  expect_exit: 2
  argv:
  - fly
  - --trajectory
  - hover
  - --out_dir
  - '{dir}/flight'
  - --scenario_text
  - '{director: {backend: chat, chat_api_key: sk-acdc-test-9f8e7d6c5b4a, chat_timeout_s: -1}}'
  secret: sk-acdc-test-9f8e7d6c5b4a
- id: secret.1
  category: secret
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
  - '{refinement: {oracle: {kind: vlm, vlm_api_key: sk-acdc-test-9f8e7d6c5b4a, vlm_max_retries: -1}}}'
  secret: sk-acdc-test-9f8e7d6c5b4a
- id: secret.2
  category: secret
  expect_exit: 2
  argv:
  - run
  - --no_meshcat
  - --scenario_text
  - '{director: {chat_api_key: sk-acdc-test-9f8e7d6c5b4a}, refinement: {iterations: 0}}'
  secret: sk-acdc-test-9f8e7d6c5b4a
- id: secret.3
  category: secret
  expect_exit: 2
  argv:
  - scan
  - --scenario_text
  - '[director: {chat_api_key: sk-acdc-test-9f8e7d6c5b4a}]'
  secret: sk-acdc-test-9f8e7d6c5b4a
- id: secret.4
  category: secret
  expect_exit: 2
  argv:
  - reconstruct
  - --scenario_text
  - '{director: {chat_api_key: sk-acdc-test-9f8e7d6c5b4a, chat_api_key: sk-acdc-test-9f8e7d6c5b4a}}'
  secret: sk-acdc-test-9f8e7d6c5b4a
- id: secret.5
  category: secret
  expect_exit: 2
  argv:
  - render
  - --pose
  - 2.0,2.0,1.5,0
  - --out
  - '{dir}/view.png'
  - --scenario_text
  - '{director: {chat_api_key: sk-acdc-test-9f8e7d6c5b4a, backend: chat, chat_base_url: ''not a url sk-acdc-test-9f8e7d6c5b4a''}}'
  secret: sk-acdc-test-9f8e7d6c5b4a
