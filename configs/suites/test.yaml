name: test
version: 2
description: '36 draws from the held-out random/test family (wider than random/train on every axis: k_e 7e2..2e5 N/m, f_d,
  wall offset, x_d depth, noise, stiffness-switch ratio, every profile range), other env seeds: never used for tuning, training
  or selection'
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
      slope: -0.07197150197538689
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
      depth_m: 0.008326735242903234
      center_m: 0.27271348217703945
      half_width_m: 0.11856862201453983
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
      slope: 0.030992449955344503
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
      - 10163.981182347652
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
      amplitude_m: 0.004243259058270686
      wavelength_m: 0.16601418763425752
      phase_rad: 3.0643606899895537
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 63756.420679427494
      - 103938.10215751416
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
      depth_m: 0.007047395448340701
      center_m: 0.3075566628693471
      half_width_m: 0.08627091352164915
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
      slope: 0.03320841939912707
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
      height_m: 0.0027540454361747566
      position_m: 0.12937854358312906
      ramp_slope: 0.11585840328008021
    stiffness:
      kind: constant
      k_e_n_per_m: 938.8842285301768
    contact: spring
  force:
    kind: sine
    mean_n: 45.39743741641331
    amplitude_n: 9.079487483282662
    frequency_hz: 0.5735850463600582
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
    noise_std_n: 0.0
    lowpass_hz: null
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/08
  description: ''
  wall:
    x_e_m: 0.39332850388118823
    profile:
      kind: indent
      depth_m: 0.013523418842522889
      center_m: 0.3077445804983354
      half_width_m: 0.04811210158152966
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
      amplitude_m: 0.0018389385560188957
      wavelength_m: 0.22450805368102192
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
      depth_m: 0.004936969647483083
      center_m: 0.1544835494658592
      half_width_m: 0.046169720339232105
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
    x_e_m: 0.4017459096693364
    profile:
      kind: step
      height_m: 0.004029658664346365
      position_m: 0.23346544166204714
      ramp_slope: 0.09042185978394948
    stiffness:
      kind: constant
      k_e_n_per_m: 20134.03654431804
    contact: spring
  force:
    kind: sine
    mean_n: 32.64106240345787
    amplitude_n: 6.528212480691575
    frequency_hz: 0.6349572028119677
  x_d_m: 0.41576373680904105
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
    x_e_m: 0.39361902731041176
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 15206.255253877052
    contact: spring
  force:
    kind: sine
    mean_n: 49.248169827848095
    amplitude_n: 9.84963396556962
    frequency_hz: 0.770637648351544
  x_d_m: 0.4324716966113069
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
- name: test/13
  description: ''
  wall:
    x_e_m: 0.3909825975095755
    profile:
      kind: sinusoid
      amplitude_m: 0.0019610338094436693
      wavelength_m: 0.24755194942592754
      phase_rad: 4.8322138289605965
    stiffness:
      kind: constant
      k_e_n_per_m: 845.9107175214856
    contact: spring
  force:
    kind: sine
    mean_n: 39.28671817525664
    amplitude_n: 7.857343635051328
    frequency_hz: 0.9965018463861484
  x_d_m: 0.4033990916453577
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
- name: test/14
  description: ''
  wall:
    x_e_m: 0.394681037438821
    profile:
      kind: indent
      depth_m: 0.010115066265637703
      center_m: 0.20363299036158672
      half_width_m: 0.07308793485795266
    stiffness:
      kind: constant
      k_e_n_per_m: 1060.8153191090396
    contact: spring
  force:
    kind: ramp
    from_n: 89.4858112025458
    to_n: 69.26120512643409
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4250053266263343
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
- name: test/15
  description: ''
  wall:
    x_e_m: 0.3966855331428077
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 54068.904659525724
    contact: spring
  force:
    kind: constant
    f_d_n: 84.47714908123613
  x_d_m: 0.44124162895071717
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
    noise_std_n: 1.1535256372254492
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/16
  description: ''
  wall:
    x_e_m: 0.40297428280032127
    profile:
      kind: tilt
      slope: -0.022585383267078984
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 18747.580042339498
      - 19495.871275054116
      switch_times_s:
      - 2.18
    contact: spring
  force:
    kind: ramp
    from_n: 57.56371488013103
    to_n: 69.45844706099678
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.41591524195318225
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
- name: test/17
  description: ''
  wall:
    x_e_m: 0.41058418238143013
    profile:
      kind: burr
      height_m: 0.0049987319039699815
      center_m: 0.20517389603176311
      half_width_m: 0.07324145710378102
    stiffness:
      kind: constant
      k_e_n_per_m: 1338.3995128992165
    contact: spring
  force:
    kind: step
    f_d_n:
    - 20.547711350073612
    - 13.720974248826622
    switch_times_s:
    - 2.668
  x_d_m: 0.4014856803673836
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
- name: test/18
  description: ''
  wall:
    x_e_m: 0.40084847104088345
    profile:
      kind: step
      height_m: 0.002655596858368952
      position_m: 0.12277631441237238
      ramp_slope: 0.1479551984331957
    stiffness:
      kind: constant
      k_e_n_per_m: 3196.183378704974
    contact: spring
  force:
    kind: sine
    mean_n: 55.26072536279815
    amplitude_n: 11.05214507255963
    frequency_hz: 0.7503479443687209
  x_d_m: 0.42244625610644093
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
    x_e_m: 0.39850905700104333
    profile:
      kind: tilt
      slope: -0.06270782473623444
    stiffness:
      kind: constant
      k_e_n_per_m: 182550.51208384632
    contact: spring
  force:
    kind: constant
    f_d_n: 55.04713045869184
  x_d_m: 0.4300311200209088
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
    noise_std_n: 1.1224437067635464
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/20
  description: ''
  wall:
    x_e_m: 0.39692881561495663
    profile:
      kind: indent
      depth_m: 0.0025077716608877367
      center_m: 0.13296586158340867
      half_width_m: 0.08349293666178076
    stiffness:
      kind: constant
      k_e_n_per_m: 1537.3834807976625
    contact: spring
  force:
    kind: sine
    mean_n: 69.93854649986173
    amplitude_n: 13.987709299972346
    frequency_hz: 0.5483624770613004
  x_d_m: 0.4131813758241097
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
    x_e_m: 0.38745950626286246
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 136984.90194299875
    contact: spring
  force:
    kind: sine
    mean_n: 50.52323324342433
    amplitude_n: 10.104646648684867
    frequency_hz: 0.6538000813868297
  x_d_m: 0.40542967094786997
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
    noise_std_n: 0.8508518829864757
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/22
  description: ''
  wall:
    x_e_m: 0.38642924251795663
    profile:
      kind: indent
      depth_m: 0.013587443552332192
      center_m: 0.1287723839687261
      half_width_m: 0.09181268426482128
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 110116.02860251977
      - 232149.08420213748
      switch_times_s:
      - 1.851
    contact: spring
  force:
    kind: sine
    mean_n: 81.81817881801982
    amplitude_n: 16.363635763603963
    frequency_hz: 0.3385043119357082
  x_d_m: 0.4146921263659323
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
    x_e_m: 0.39691308696205674
    profile:
      kind: sinusoid
      amplitude_m: 0.0035288498343157395
      wavelength_m: 0.19300721682887464
      phase_rad: 3.3245291292697257
    stiffness:
      kind: constant
      k_e_n_per_m: 41598.88875245177
    contact: spring
  force:
    kind: ramp
    from_n: 68.40910729653527
    to_n: 92.09524616310465
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4422427992761824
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
    noise_std_n: 1.85967849429038
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/24
  description: ''
  wall:
    x_e_m: 0.4050926494032599
    profile:
      kind: burr
      height_m: 0.00456472185510203
      center_m: 0.28801874012327755
      half_width_m: 0.08159829632531566
    stiffness:
      kind: constant
      k_e_n_per_m: 9735.232538591586
    contact: spring
  force:
    kind: sine
    mean_n: 81.70359209786633
    amplitude_n: 16.340718419573268
    frequency_hz: 0.7154969815010317
  x_d_m: 0.4459924073848575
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
    noise_std_n: 0.746757806675118
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/25
  description: ''
  wall:
    x_e_m: 0.41272178556743605
    profile:
      kind: indent
      depth_m: 0.0032342527251031494
      center_m: 0.21012185966678404
      half_width_m: 0.08199233911336584
    stiffness:
      kind: constant
      k_e_n_per_m: 955.5167127102621
    contact: spring
  force:
    kind: sine
    mean_n: 23.12856257718707
    amplitude_n: 4.625712515437414
    frequency_hz: 0.7514615025925404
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
      depth_m: 0.01219692649486561
      center_m: 0.09044593392467941
      half_width_m: 0.0950339623626478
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
      height_m: 0.002786261410027194
      center_m: 0.17911494039724127
      half_width_m: 0.08395571038342914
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
      depth_m: 0.006149376039012741
      center_m: 0.08583020643875527
      half_width_m: 0.07430620866435074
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
      height_m: 0.006420493731714767
      center_m: 0.11324303100604134
      half_width_m: 0.11145300791008825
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
      slope: 0.05346929501912988
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 183934.3590642483
      - 366916.43425805285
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
      height_m: 0.003953182692633046
      position_m: 0.2970435214308605
      ramp_slope: 0.06653603843024984
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 937.2625674523201
      - 2090.9438687596453
      switch_times_s:
      - 2.604
    contact: spring
  force:
    kind: constant
    f_d_n: 47.19272306989985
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
    noise_std_n: 0.0
    lowpass_hz: null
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
    x_e_m: 0.39882823294109215
    profile:
      kind: step
      height_m: 0.0013243057728045873
      position_m: 0.30769202715204974
      ramp_slope: 0.13591340153945342
    stiffness:
      kind: constant
      k_e_n_per_m: 37588.37105636975
    contact: spring
  force:
    kind: ramp
    from_n: 64.14034405668122
    to_n: 74.00811189073715
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4079975331524543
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
    noise_std_n: 1.529573965864515
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/34
  description: ''
  wall:
    x_e_m: 0.4050585002205995
    profile:
      kind: indent
      depth_m: 0.004356442745721524
      center_m: 0.22690977631140608
      half_width_m: 0.06452745665397518
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 1418.679271600903
      - 3285.9552541928165
      switch_times_s:
      - 1.311
    contact: spring
  force:
    kind: constant
    f_d_n: 67.37378169034214
  x_d_m: 0.4277729845014043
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
    noise_std_n: 0.9015744946865374
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: test/35
  description: ''
  wall:
    x_e_m: 0.4015257791984897
    profile:
      kind: indent
      depth_m: 0.004108014165267326
      center_m: 0.2054918382681022
      half_width_m: 0.09270432246761626
    stiffness:
      kind: constant
      k_e_n_per_m: 5614.312198447786
    contact: spring
  force:
    kind: step
    f_d_n:
    - 78.59600009700935
    - 50.27304838928614
    switch_times_s:
    - 1.758
  x_d_m: 0.43916345641376675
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
    noise_std_n: 1.8719210758679439
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
