duration: 2
duration: 3
