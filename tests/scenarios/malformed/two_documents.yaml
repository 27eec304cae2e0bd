# expect: a second YAML document
duration: 10
---
duration: 20
