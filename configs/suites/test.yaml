name: test
version: 2
description: '36 draws from the held-out random/test family (wider than random/train on every axis: k_e 7e2..2e5 N/m, f_d,
  wall offset, x_d depth, noise), other env seeds: never used for tuning, training or selection'
generated_by: fti suite build test --family random/test --n 36 --seed 5000 --seeds 100 101 --version 2
seeds:
- 100
- 101
scenarios:
- name: test/00
  description: ''
  wall:
    x_e_m: 0.3875370006769565
    profile:
      kind: tilt
      slope: -0.0479810013169246
    stiffness:
      kind: constant
      k_e_n_per_m: 957.2488055809383
    contact: spring
  force:
    kind: sine
    mean_n: 28.29824568195398
    amplitude_n: 5.659649136390796
    frequency_hz: 0.6028939895752674
  x_d_m: 0.4185550011320386
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/01
  description: ''
  wall:
    x_e_m: 0.39967503579494373
    profile:
      kind: indent
      depth_m: 0.0058933755340942985
      center_m: 0.2605945684808662
      half_width_m: 0.09910538875908739
    stiffness:
      kind: constant
      k_e_n_per_m: 35554.99983372794
    contact: spring
  force:
    kind: constant
    f_d_n: 72.73036404427144
  x_d_m: 0.42298784456769595
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/02
  description: ''
  wall:
    x_e_m: 0.3960207969109678
    profile:
      kind: tilt
      slope: 0.020661633303562993
    stiffness:
      kind: constant
      k_e_n_per_m: 1065.831088619704
    contact: spring
  force:
    kind: ramp
    from_n: 58.426209325129875
    to_n: 80.38161246611196
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4177801543927375
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/03
  description: ''
  wall:
    x_e_m: 0.40494652402952624
    profile:
      kind: flat
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 5542.595661395309
      - 8768.60036656444
      switch_times_s:
      - 1.708
    contact: spring
  force:
    kind: constant
    f_d_n: 45.543561309205614
  x_d_m: 0.41223361190872726
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/04
  description: ''
  wall:
    x_e_m: 0.4034064774397675
    profile:
      kind: sinusoid
      amplitude_m: 0.002839536911419179
      wavelength_m: 0.14695632903216266
      phase_rad: 3.0643606899895537
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 63756.420679427494
      - 92275.30750110184
      switch_times_s:
      - 2.883
    contact: spring
  force:
    kind: ramp
    from_n: 32.02207889532717
    to_n: 26.26892192195877
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4287880429341997
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.5706682832904079
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/05
  description: ''
  wall:
    x_e_m: 0.38786559459191056
    profile:
      kind: indent
      depth_m: 0.005106089506671201
      center_m: 0.28963055239112256
      half_width_m: 0.07891932095103071
    stiffness:
      kind: constant
      k_e_n_per_m: 196497.56935206088
    contact: spring
  force:
    kind: ramp
    from_n: 49.80168685427426
    to_n: 25.354705067176454
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.44348751496141614
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 1.161568768173798
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/06
  description: ''
  wall:
    x_e_m: 0.40820927012199854
    profile:
      kind: tilt
      slope: 0.022138946266084716
    stiffness:
      kind: constant
      k_e_n_per_m: 3022.904493421872
    contact: spring
  force:
    kind: sine
    mean_n: 23.601330190300544
    amplitude_n: 4.720266038060109
    frequency_hz: 0.6021567030867345
  x_d_m: 0.43169410498282046
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 1.6644412515933322
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/07
  description: ''
  wall:
    x_e_m: 0.4073256407532572
    profile:
      kind: step
      height_m: 0.0020023116778141465
      position_m: 0.14114878631927422
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 938.8842285301768
    contact: spring
  force:
    kind: sine
    mean_n: 64.39380246006016
    amplitude_n: 12.878760492012033
    frequency_hz: 0.524239332441742
  x_d_m: 0.43488420123216454
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 1.5462944637694191
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/08
  description: ''
  wall:
    x_e_m: 0.39332850388118823
    profile:
      kind: indent
      depth_m: 0.009091334672321778
      center_m: 0.2897871504152795
      half_width_m: 0.05507006348845604
    stiffness:
      kind: constant
      k_e_n_per_m: 22098.312774476814
    contact: spring
  force:
    kind: sine
    mean_n: 37.21827147946419
    amplitude_n: 7.443654295892839
    frequency_hz: 0.4473536600717797
  x_d_m: 0.4278562618089673
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 1.0989373605849169
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/09
  description: ''
  wall:
    x_e_m: 0.4040044361387547
    profile:
      kind: sinusoid
      amplitude_m: 0.0013368365975118097
      wavelength_m: 0.18389982337748753
      phase_rad: 0.9193047017450865
    stiffness:
      kind: constant
      k_e_n_per_m: 28312.497536505907
    contact: spring
  force:
    kind: ramp
    from_n: 33.04457623415628
    to_n: 39.36019185390381
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.41937174781474057
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.16180765840758088
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/10
  description: ''
  wall:
    x_e_m: 0.38846143248252285
    profile:
      kind: indent
      depth_m: 0.0038073659369126664
      center_m: 0.16206962455488266
      half_width_m: 0.05385607521202007
    stiffness:
      kind: constant
      k_e_n_per_m: 5497.094835607651
    contact: spring
  force:
    kind: ramp
    from_n: 70.47518910781785
    to_n: 36.97651353791944
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.41681563468229715
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/11
  description: ''
  wall:
    x_e_m: 0.4129411795484049
    profile:
      kind: step
      height_m: 0.002731233522483637
      position_m: 0.22788786805170594
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 20134.03654431804
    contact: spring
  force:
    kind: sine
    mean_n: 45.31639483796211
    amplitude_n: 9.063278967592423
    frequency_hz: 0.38817133230355066
  x_d_m: 0.427909849448894
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/12
  description: ''
  wall:
    x_e_m: 0.38600442303236
    profile:
      kind: step
      height_m: 0.0028331915899660635
      position_m: 0.1913284528742616
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 4162.85553242622
    contact: spring
  force:
    kind: ramp
    from_n: 68.49727953295724
    to_n: 92.8604749841664
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4139000099925072
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 1.3339244712296623
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/13
  description: ''
  wall:
    x_e_m: 0.38720537554721557
    profile:
      kind: step
      height_m: 0.002538141433912187
      position_m: 0.16476458180068437
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 143210.755756389
    contact: spring
  force:
    kind: sine
    mean_n: 89.67204809870141
    amplitude_n: 17.934409619740283
    frequency_hz: 0.6105684642650406
  x_d_m: 0.4449052745919995
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.2291654825235915
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/14
  description: ''
  wall:
    x_e_m: 0.40806069018649416
    profile:
      kind: step
      height_m: 0.0018271983714488167
      position_m: 0.29862882987345546
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 25686.957578007426
    contact: spring
  force:
    kind: ramp
    from_n: 35.54931882133706
    to_n: 52.1811188360203
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4306930459687371
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 1.050202411800701
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/15
  description: ''
  wall:
    x_e_m: 0.38642758940282634
    profile:
      kind: step
      height_m: 0.0021089743549741573
      position_m: 0.1779035542853844
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 2385.7546686884857
    contact: spring
  force:
    kind: constant
    f_d_n: 76.86244342607569
  x_d_m: 0.4260678388590994
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/16
  description: ''
  wall:
    x_e_m: 0.40345568571063073
    profile:
      kind: sinusoid
      amplitude_m: 0.0019187904960043676
      wavelength_m: 0.16479631248046095
      phase_rad: 4.734050160987725
    stiffness:
      kind: constant
      k_e_n_per_m: 19673.72229475939
    contact: spring
  force:
    kind: step
    f_d_n:
    - 59.93570700080308
    - 49.045679071457904
    switch_times_s:
    - 1.738
  x_d_m: 0.42607789500661736
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.600692752287923
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/17
  description: ''
  wall:
    x_e_m: 0.41438655952995873
    profile:
      kind: indent
      depth_m: 0.008822448635048032
      center_m: 0.10594272146953419
      half_width_m: 0.06342735997136373
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 7338.0809680773555
      - 4629.7239774638065
      switch_times_s:
      - 2.78
    contact: spring
  force:
    kind: ramp
    from_n: 36.851014730137294
    to_n: 52.41414865218319
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.42684048357519877
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.43864582243128136
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/18
  description: ''
  wall:
    x_e_m: 0.3916378799392701
    profile:
      kind: sinusoid
      amplitude_m: 0.001622312805322045
      wavelength_m: 0.1980627994182622
      phase_rad: 2.071456264098193
    stiffness:
      kind: constant
      k_e_n_per_m: 34246.75439173561
    contact: spring
  force:
    kind: ramp
    from_n: 25.62705105723978
    to_n: 14.913606882546954
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4269064133358828
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/19
  description: ''
  wall:
    x_e_m: 0.4013098512481678
    profile:
      kind: tilt
      slope: -0.008506643888290907
    stiffness:
      kind: constant
      k_e_n_per_m: 8933.237204991407
    contact: spring
  force:
    kind: constant
    f_d_n: 82.55011620110707
  x_d_m: 0.4366256976665745
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.5193130708686521
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/20
  description: ''
  wall:
    x_e_m: 0.39211956633312123
    profile:
      kind: step
      height_m: 0.001527255032964387
      position_m: 0.28661548483852983
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 8213.744974303994
    contact: spring
  force:
    kind: step
    f_d_n:
    - 83.17895941538261
    - 112.8680373126203
    switch_times_s:
    - 2.168
  x_d_m: 0.4197592600785915
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/21
  description: ''
  wall:
    x_e_m: 0.3910965479960908
    profile:
      kind: flat
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 1112.8689896962048
      - 1922.8146864588628
      switch_times_s:
      - 1.009
    contact: spring
  force:
    kind: sine
    mean_n: 46.900699908000824
    amplitude_n: 9.380139981600164
    frequency_hz: 0.9635877017311192
  x_d_m: 0.43238292766551334
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/22
  description: ''
  wall:
    x_e_m: 0.406001139499296
    profile:
      kind: flat
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 107922.01557413192
      - 136653.3455033616
      switch_times_s:
      - 1.095
    contact: spring
  force:
    kind: step
    f_d_n:
    - 69.17445560349628
    - 61.056661594123646
    switch_times_s:
    - 2.234
  x_d_m: 0.4264557622188136
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/23
  description: ''
  wall:
    x_e_m: 0.41100234251540974
    profile:
      kind: sinusoid
      amplitude_m: 0.002815366439855763
      wavelength_m: 0.12765234784822693
      phase_rad: 5.30838671492491
    stiffness:
      kind: constant
      k_e_n_per_m: 39266.285302935576
    contact: spring
  force:
    kind: step
    f_d_n:
    - 49.91286536928982
    - 71.3782061683437
    switch_times_s:
    - 2.7
  x_d_m: 0.4259989352033223
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/24
  description: ''
  wall:
    x_e_m: 0.38665078165872724
    profile:
      kind: tilt
      slope: -0.01596011543815168
    stiffness:
      kind: constant
      k_e_n_per_m: 106993.60446620725
    contact: spring
  force:
    kind: constant
    f_d_n: 65.23162350814974
  x_d_m: 0.4164632104445032
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/25
  description: ''
  wall:
    x_e_m: 0.41272178556743605
    profile:
      kind: flat
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 70098.36487049035
      - 74318.92442467045
      switch_times_s:
      - 2.05
    contact: spring
  force:
    kind: constant
    f_d_n: 66.69951586805067
  x_d_m: 0.4321618594894007
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.28755696141919973
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/26
  description: ''
  wall:
    x_e_m: 0.4116332647291105
    profile:
      kind: indent
      depth_m: 0.008275031689148069
      center_m: 0.10870494493723284
      half_width_m: 0.08439622647665487
    stiffness:
      kind: constant
      k_e_n_per_m: 40973.92705597794
    contact: spring
  force:
    kind: constant
    f_d_n: 55.78721923673608
  x_d_m: 0.4377182978465455
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.9328921784057235
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/27
  description: ''
  wall:
    x_e_m: 0.4049757044405462
    profile:
      kind: burr
      height_m: 0.0020992377907859657
      center_m: 0.18259578366436774
      half_width_m: 0.07747231898964323
    stiffness:
      kind: constant
      k_e_n_per_m: 2303.90290551635
    contact: spring
  force:
    kind: sine
    mean_n: 85.31504179555685
    amplitude_n: 17.06300835911137
    frequency_hz: 0.2519184349407376
  x_d_m: 0.4197933489589287
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/28
  description: ''
  wall:
    x_e_m: 0.3930031741056281
    profile:
      kind: indent
      depth_m: 0.004553462177853995
      center_m: 0.1048585053656294
      half_width_m: 0.07144138041521922
    stiffness:
      kind: constant
      k_e_n_per_m: 1643.8127698181443
    contact: spring
  force:
    kind: constant
    f_d_n: 77.89285892579407
  x_d_m: 0.41011988925453374
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 1.3270203972258345
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/29
  description: ''
  wall:
    x_e_m: 0.405873605187226
    profile:
      kind: burr
      height_m: 0.004335688450286011
      center_m: 0.12770252583836778
      half_width_m: 0.09465812994380517
    stiffness:
      kind: constant
      k_e_n_per_m: 32683.361317134477
    contact: spring
  force:
    kind: sine
    mean_n: 73.15332208316715
    amplitude_n: 14.630664416633431
    frequency_hz: 0.32058609383798065
  x_d_m: 0.4169966466279657
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.5148530260668744
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/30
  description: ''
  wall:
    x_e_m: 0.39697687530115494
    profile:
      kind: tilt
      slope: 0.03564619667941993
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 183934.3590642483
      - 310121.38084246765
      switch_times_s:
      - 1.773
    contact: spring
  force:
    kind: constant
    f_d_n: 45.65988807317187
  x_d_m: 0.4221042431429557
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/31
  description: ''
  wall:
    x_e_m: 0.39151662204286186
    profile:
      kind: step
      height_m: 0.0026875329672188834
      position_m: 0.28086960119238374
      ramp_slope: 0.1
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 937.2625674523201
      - 1719.7964553114514
      switch_times_s:
      - 2.604
    contact: spring
  force:
    kind: constant
    f_d_n: 27.402028822687384
  x_d_m: 0.40181406633930256
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 1.1613129475056323
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/32
  description: ''
  wall:
    x_e_m: 0.4086238612916182
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 990.2156241460723
    contact: spring
  force:
    kind: ramp
    from_n: 77.55261343539067
    to_n: 89.10572991758558
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4220953081233231
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.2250577398858229
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/33
  description: ''
  wall:
    x_e_m: 0.3859480791257194
    profile:
      kind: step
      height_m: 0.0011853175844597642
      position_m: 0.2897433559600414
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 37588.37105636975
    contact: spring
  force:
    kind: ramp
    from_n: 79.43505115459008
    to_n: 91.76373549591678
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4376203675227504
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/34
  description: ''
  wall:
    x_e_m: 0.3941977962452407
    profile:
      kind: flat
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 9487.199045360208
      - 5640.468582608246
      switch_times_s:
      - 1.228
    contact: spring
  force:
    kind: sine
    mean_n: 26.661753510564267
    amplitude_n: 5.332350702112854
    frequency_hz: 0.30537216481705054
  x_d_m: 0.4349158544602281
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 1.2630357291319647
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/35
  description: ''
  wall:
    x_e_m: 0.40476412092535613
    profile:
      kind: burr
      height_m: 0.00322183876011234
      center_m: 0.17363384127569476
      half_width_m: 0.06824305553608895
    stiffness:
      kind: constant
      k_e_n_per_m: 4495.164352359745
    contact: spring
  force:
    kind: ramp
    from_n: 50.85603390067929
    to_n: 33.6745738620279
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.44239733339800624
  motion:
    length_m: 0.4
    start_s: 0.25
    end_s: 3.75
    z_start_m: 0.3
  initial:
    kind: just_contact
  duration_s: 4.0
  control_hz: 500
  physics_hz: 2000
  sensor:
    bias_n: 0.0
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
