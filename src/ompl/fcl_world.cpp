// FCL collision checking of polygon worlds: being written (issue 4).
