name: paper
version: 2
description: "The seven simulation cases of Lee & Buss (2008), section 4 (ideal sensor: one seed suffices)"
seeds: [0]
scenarios: [paper/fig5, paper/fig6, paper/fig7, paper/fig8, paper/fig9, paper/fig10, paper/fig11]
