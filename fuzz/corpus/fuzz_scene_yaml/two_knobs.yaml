crowdedness: 0.9
backdrop: false
