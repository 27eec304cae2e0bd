# expect: tabs.yaml:3:1: tab character in the indentation
robots:
	radius: 0.3
