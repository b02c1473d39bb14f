name: dev
version: 2
description: '36 draws from random/train (the training family), env seeds 0 1 (a scenario without sensor noise runs once):
  for model selection and monitoring'
generated_by: fti suite build dev --family random/train --n 36 --seed 1000 --seeds 0 1 --version 2
seeds:
- 0
- 1
scenarios:
- name: dev/00
  description: ''
  wall:
    x_e_m: 0.40610744441811847
    profile:
      kind: sinusoid
      amplitude_m: 0.001008119856361697
      wavelength_m: 0.14345108307440632
      phase_rad: 1.2003163481418562
    stiffness:
      kind: constant
      k_e_n_per_m: 11034.978108937226
    contact: spring
  force:
    kind: step
    f_d_n:
    - 36.8927359185111
    - 46.25174243091357
    switch_times_s:
    - 2.262
  x_d_m: 0.41068653386503945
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
- name: dev/01
  description: ''
  wall:
    x_e_m: 0.40305208631724115
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 2397.2582625082036
    contact: spring
  force:
    kind: ramp
    from_n: 36.8229697987273
    to_n: 25.920175766603368
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.43605349362119017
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
- name: dev/02
  description: ''
  wall:
    x_e_m: 0.39272900637293806
    profile:
      kind: burr
      height_m: 0.002164099622376572
      center_m: 0.17624732218617598
      half_width_m: 0.06605139560693507
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 89028.19357363862
      - 117325.1853053889
      switch_times_s:
      - 1.894
    contact: spring
  force:
    kind: constant
    f_d_n: 76.55268008069442
  x_d_m: 0.4143851538651704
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
- name: dev/03
  description: ''
  wall:
    x_e_m: 0.40881116299272907
    profile:
      kind: burr
      height_m: 0.004232070832264677
      center_m: 0.10190151722999757
      half_width_m: 0.07270418941276144
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 42071.617094778456
      - 22838.986870133413
      switch_times_s:
      - 1.629
    contact: spring
  force:
    kind: step
    f_d_n:
    - 53.52121913196354
    - 26.91521276918994
    switch_times_s:
    - 1.957
  x_d_m: 0.429246674953847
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
    noise_std_n: 0.6109018784579688
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/04
  description: ''
  wall:
    x_e_m: 0.4003928356195542
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 51612.6526033663
    contact: spring
  force:
    kind: step
    f_d_n:
    - 56.265483695931515
    - 69.46559080690537
    switch_times_s:
    - 2.786
  x_d_m: 0.4091200667033438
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
- name: dev/05
  description: ''
  wall:
    x_e_m: 0.4003346204360634
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 3961.694881723409
    contact: spring
  force:
    kind: constant
    f_d_n: 31.025119551023288
  x_d_m: 0.4331304321484829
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
    noise_std_n: 0.692369724073463
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/06
  description: ''
  wall:
    x_e_m: 0.40415503006229864
    profile:
      kind: burr
      height_m: 0.0028138131362151946
      center_m: 0.15485692419367686
      half_width_m: 0.06613832487145527
    stiffness:
      kind: constant
      k_e_n_per_m: 2395.057937305808
    contact: spring
  force:
    kind: step
    f_d_n:
    - 57.64502272940939
    - 53.68857090710029
    switch_times_s:
    - 1.692
  x_d_m: 0.43643118954372856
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
    noise_std_n: 0.15982969851935483
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/07
  description: ''
  wall:
    x_e_m: 0.403499872876908
    profile:
      kind: indent
      depth_m: 0.0075899439497693665
      center_m: 0.27713873013833634
      half_width_m: 0.09677116050371327
    stiffness:
      kind: constant
      k_e_n_per_m: 6383.873422469271
    contact: spring
  force:
    kind: constant
    f_d_n: 31.5900492783514
  x_d_m: 0.4298873072164215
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
- name: dev/08
  description: ''
  wall:
    x_e_m: 0.40414497099782404
    profile:
      kind: tilt
      slope: 0.015987263064890803
    stiffness:
      kind: constant
      k_e_n_per_m: 7381.205002941185
    contact: spring
  force:
    kind: ramp
    from_n: 67.8783878834752
    to_n: 42.916822745278054
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4145551580562579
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
- name: dev/09
  description: ''
  wall:
    x_e_m: 0.4060293689283151
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 6759.329603844774
    contact: spring
  force:
    kind: step
    f_d_n:
    - 46.42699011469894
    - 28.225004607489815
    switch_times_s:
    - 2.28
  x_d_m: 0.4364100642591081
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
    noise_std_n: 0.44501433691357783
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/10
  description: ''
  wall:
    x_e_m: 0.40092937981892945
    profile:
      kind: sinusoid
      amplitude_m: 0.0009310536275663413
      wavelength_m: 0.12919647252369687
      phase_rad: 2.9644460414529994
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 4681.9783268075125
      - 5821.242467092848
      switch_times_s:
      - 1.502
    contact: spring
  force:
    kind: sine
    mean_n: 28.088804607996945
    amplitude_n: 5.617760921599389
    frequency_hz: 0.6380006820956466
  x_d_m: 0.4257777385808227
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
    noise_std_n: 0.8002380500563622
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/11
  description: ''
  wall:
    x_e_m: 0.3987352494540513
    profile:
      kind: step
      height_m: 0.0015670177304573114
      position_m: 0.17257244580633085
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 1374.8922352522131
    contact: spring
  force:
    kind: constant
    f_d_n: 46.58121263630472
  x_d_m: 0.40768004798595325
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
    noise_std_n: 0.1442485620066944
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/12
  description: ''
  wall:
    x_e_m: 0.4000626793568486
    profile:
      kind: step
      height_m: 0.001158049027157642
      position_m: 0.11705064889324912
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 5269.749555966669
    contact: spring
  force:
    kind: ramp
    from_n: 53.63058552733533
    to_n: 33.37425602283913
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.42401100479721343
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
- name: dev/13
  description: ''
  wall:
    x_e_m: 0.4082125370613536
    profile:
      kind: step
      height_m: 0.0021666309815538878
      position_m: 0.1939141390618087
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 22818.917645447473
    contact: spring
  force:
    kind: sine
    mean_n: 57.322379642599294
    amplitude_n: 11.46447592851986
    frequency_hz: 0.6696691555543215
  x_d_m: 0.41594448749972357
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
    noise_std_n: 0.8315847337698011
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/14
  description: ''
  wall:
    x_e_m: 0.40603885092491904
    profile:
      kind: indent
      depth_m: 0.0049820329118727465
      center_m: 0.27630271317139465
      half_width_m: 0.08367718518927636
    stiffness:
      kind: constant
      k_e_n_per_m: 11495.692985326541
    contact: spring
  force:
    kind: step
    f_d_n:
    - 28.89499255978957
    - 31.508446748343598
    switch_times_s:
    - 2.271
  x_d_m: 0.4086746493086883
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
- name: dev/15
  description: ''
  wall:
    x_e_m: 0.4073276344710751
    profile:
      kind: tilt
      slope: 0.017483416108415792
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 86184.73546224812
      - 108144.15258754775
      switch_times_s:
      - 1.75
    contact: spring
  force:
    kind: step
    f_d_n:
    - 72.23562227235576
    - 87.48200675007463
    switch_times_s:
    - 1.86
  x_d_m: 0.4205247336190016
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
    noise_std_n: 0.4164652218471918
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/16
  description: ''
  wall:
    x_e_m: 0.40088196654211605
    profile:
      kind: sinusoid
      amplitude_m: 0.0012246644135590183
      wavelength_m: 0.10285802322484622
      phase_rad: 5.68675456376727
    stiffness:
      kind: constant
      k_e_n_per_m: 26038.794294336956
    contact: spring
  force:
    kind: constant
    f_d_n: 53.79672712366247
  x_d_m: 0.4150487823288651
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
- name: dev/17
  description: ''
  wall:
    x_e_m: 0.3930512724981407
    profile:
      kind: sinusoid
      amplitude_m: 0.002185364948676497
      wavelength_m: 0.09185366003269439
      phase_rad: 1.34264947458494
    stiffness:
      kind: constant
      k_e_n_per_m: 69394.07178881222
    contact: spring
  force:
    kind: ramp
    from_n: 59.625820335620794
    to_n: 57.10567791403237
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4092383779240088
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
    noise_std_n: 0.9240006307390476
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/18
  description: ''
  wall:
    x_e_m: 0.3993510904632542
    profile:
      kind: indent
      depth_m: 0.003789183725740453
      center_m: 0.15511039618672695
      half_width_m: 0.08908513640189358
    stiffness:
      kind: constant
      k_e_n_per_m: 8620.03263530585
    contact: spring
  force:
    kind: constant
    f_d_n: 76.5556653203572
  x_d_m: 0.41174817703609706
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
- name: dev/19
  description: ''
  wall:
    x_e_m: 0.4057677517693807
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 4463.369447508046
    contact: spring
  force:
    kind: ramp
    from_n: 64.56010208876508
    to_n: 58.460061046022254
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.42507687319061294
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
    noise_std_n: 0.982778896624466
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/20
  description: ''
  wall:
    x_e_m: 0.39024137931400094
    profile:
      kind: step
      height_m: 0.0010859059987183188
      position_m: 0.2166460758960201
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 22658.800886751727
    contact: spring
  force:
    kind: constant
    f_d_n: 67.60628184417905
  x_d_m: 0.41482626889418256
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
    noise_std_n: 0.7765754586991954
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/21
  description: ''
  wall:
    x_e_m: 0.409287199302082
    profile:
      kind: indent
      depth_m: 0.008330955852078267
      center_m: 0.23788522427520703
      half_width_m: 0.07923647793582411
    stiffness:
      kind: constant
      k_e_n_per_m: 2491.911250779147
    contact: spring
  force:
    kind: ramp
    from_n: 53.84051220166632
    to_n: 54.81716622204536
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4224923948290109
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
- name: dev/22
  description: ''
  wall:
    x_e_m: 0.4036558822088554
    profile:
      kind: sinusoid
      amplitude_m: 0.0015617981639611577
      wavelength_m: 0.17544224513692513
      phase_rad: 0.2899024800693378
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 14451.143499368205
      - 13772.614877291837
      switch_times_s:
      - 2.985
    contact: spring
  force:
    kind: constant
    f_d_n: 28.684561486558742
  x_d_m: 0.43482349973344386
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
    noise_std_n: 0.13391617942935474
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/23
  description: ''
  wall:
    x_e_m: 0.3991789837606443
    profile:
      kind: step
      height_m: 0.0020650582319075217
      position_m: 0.1261721150390367
      ramp_slope: 0.1
    stiffness:
      kind: constant
      k_e_n_per_m: 92833.30899235937
    contact: spring
  force:
    kind: constant
    f_d_n: 66.60974100476103
  x_d_m: 0.4392569070531468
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
- name: dev/24
  description: ''
  wall:
    x_e_m: 0.405231542316298
    profile:
      kind: indent
      depth_m: 0.007169080250666951
      center_m: 0.13948693100619247
      half_width_m: 0.05635983198643016
    stiffness:
      kind: constant
      k_e_n_per_m: 2124.6381180773687
    contact: spring
  force:
    kind: constant
    f_d_n: 70.0426132958555
  x_d_m: 0.42602792742566487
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
    noise_std_n: 0.5770323424548915
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/25
  description: ''
  wall:
    x_e_m: 0.40604545576013945
    profile:
      kind: step
      height_m: 0.0013304594347354841
      position_m: 0.15409322970212902
      ramp_slope: 0.1
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 30901.222336548795
      - 37181.09646826703
      switch_times_s:
      - 1.744
    contact: spring
  force:
    kind: constant
    f_d_n: 43.88233832433225
  x_d_m: 0.41424442187877236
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
    noise_std_n: 0.14727254022570613
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/26
  description: ''
  wall:
    x_e_m: 0.39394869583486053
    profile:
      kind: burr
      height_m: 0.0024161606514588414
      center_m: 0.2525217185852987
      half_width_m: 0.05354020243411465
    stiffness:
      kind: constant
      k_e_n_per_m: 18041.929237414126
    contact: spring
  force:
    kind: sine
    mean_n: 42.74582106957533
    amplitude_n: 8.549164213915066
    frequency_hz: 0.8451458314382603
  x_d_m: 0.4212454092885597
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
    noise_std_n: 0.13513361748365557
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/27
  description: ''
  wall:
    x_e_m: 0.3925581163051278
    profile:
      kind: burr
      height_m: 0.004557038141295131
      center_m: 0.10910344163913482
      half_width_m: 0.09115535297047961
    stiffness:
      kind: constant
      k_e_n_per_m: 2630.4183804547133
    contact: spring
  force:
    kind: ramp
    from_n: 67.21369842145604
    to_n: 100.77161709400424
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.4278290410224032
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
- name: dev/28
  description: ''
  wall:
    x_e_m: 0.4090344582277929
    profile:
      kind: indent
      depth_m: 0.00384476195883425
      center_m: 0.21021852418752174
      half_width_m: 0.06216580070648245
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 1107.4481687271552
      - 2039.9633974231294
      switch_times_s:
      - 1.094
    contact: spring
  force:
    kind: constant
    f_d_n: 74.22634518255482
  x_d_m: 0.40868472153686936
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
- name: dev/29
  description: ''
  wall:
    x_e_m: 0.39900533785538356
    profile:
      kind: burr
      height_m: 0.0045889768069325
      center_m: 0.24067527030038707
      half_width_m: 0.08449647235437607
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 3594.5101570165994
      - 5217.670786492591
      switch_times_s:
      - 1.091
    contact: spring
  force:
    kind: sine
    mean_n: 40.541199427036794
    amplitude_n: 8.10823988540736
    frequency_hz: 0.5280538566852618
  x_d_m: 0.43449965934957946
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
    noise_std_n: 0.6648548280392569
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/30
  description: ''
  wall:
    x_e_m: 0.40613305967320207
    profile:
      kind: flat
    stiffness:
      kind: constant
      k_e_n_per_m: 1862.4483584371092
    contact: spring
  force:
    kind: constant
    f_d_n: 67.56181002546936
  x_d_m: 0.4202260297322993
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
- name: dev/31
  description: ''
  wall:
    x_e_m: 0.3959315574138656
    profile:
      kind: indent
      depth_m: 0.006297046538637725
      center_m: 0.2803276722653252
      half_width_m: 0.0818127031212843
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 1076.061826862894
      - 758.8644954134139
      switch_times_s:
      - 2.464
    contact: spring
  force:
    kind: ramp
    from_n: 47.46631037867873
    to_n: 59.16719629336404
    start_s: 1.2
    end_s: 2.8
  x_d_m: 0.43781415990608064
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
    noise_std_n: 0.7179647141478068
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/32
  description: ''
  wall:
    x_e_m: 0.4003878447024609
    profile:
      kind: burr
      height_m: 0.0030421438258719548
      center_m: 0.2801438267962931
      half_width_m: 0.05117191391432582
    stiffness:
      kind: piecewise
      k_e_n_per_m:
      - 1176.964279153299
      - 2196.455373990295
      switch_times_s:
      - 2.122
    contact: spring
  force:
    kind: step
    f_d_n:
    - 63.979288090718555
    - 43.72805957351767
    switch_times_s:
    - 2.616
  x_d_m: 0.4367663231286457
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
- name: dev/33
  description: ''
  wall:
    x_e_m: 0.4069949268671232
    profile:
      kind: tilt
      slope: -0.007033482590280207
    stiffness:
      kind: constant
      k_e_n_per_m: 32167.76723333698
    contact: spring
  force:
    kind: step
    f_d_n:
    - 42.77080763317521
    - 39.18736008262808
    switch_times_s:
    - 1.928
  x_d_m: 0.42539902027867504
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
- name: dev/34
  description: ''
  wall:
    x_e_m: 0.4065463825874741
    profile:
      kind: indent
      depth_m: 0.005243273727273388
      center_m: 0.15103748770329428
      half_width_m: 0.05659762659886735
    stiffness:
      kind: constant
      k_e_n_per_m: 7582.915030806897
    contact: spring
  force:
    kind: constant
    f_d_n: 45.38107672899121
  x_d_m: 0.42115716055591507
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
    noise_std_n: 0.2105634134867036
    lowpass_hz: 200.0
    resolution_n: 0.0
  safety_force_n: 300.0
  contact_loss_limit_s: 1.0
- name: dev/35
  description: ''
  wall:
    x_e_m: 0.40054636397035376
    profile:
      kind: burr
      height_m: 0.004622069408023616
      center_m: 0.1578315708937713
      half_width_m: 0.07568603194331598
    stiffness:
      kind: constant
      k_e_n_per_m: 5331.60851499783
    contact: spring
  force:
    kind: constant
    f_d_n: 42.03294310424721
  x_d_m: 0.43725860875134154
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
