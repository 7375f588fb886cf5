# expect: a sweep file is a map with name and stages, got a sequence
- just
- a list
