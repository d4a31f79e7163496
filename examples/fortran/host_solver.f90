! A toy time-stepping "solver" in Fortran that embeds icetraj through its Fortran module (use
! icetraj, over the C API: docs/api.md). It owns its mesh, a 2D grid of quadrilaterals it makes
! itself, changes its air every time step, and advances a batch of ice fragments with it, one call
! per step of its own.
!
! The air is the same at every node and gusts in time, u(t) = 20 + 5 sin(40 t) m/s along x, held
! over each host step. The fragments are spheres of drag only, without gravity, so that each step
! has a closed form the host checks icetraj against: with k = rho Cd S / (2 m) and w = v - u,
!   w' = w / (1 + k |w| h),   x' = x + u h + sign(w) ln(1 + k |w| h) / k.
! Stops with code 0 when icetraj agrees with it to 1e-9 (relative), 1 otherwise.
program host_solver
  use, intrinsic :: iso_c_binding, only: c_double, c_int, c_int32_t, c_int64_t, c_ptr
  use icetraj
  implicit none
  integer, parameter :: nx = 20, ny = 4, lanes = 8, nodes = (nx + 1) * (ny + 1), cells = nx * ny
  real(c_double), parameter :: rho = 1.225d0, cd = 1.0d0, h = 2d-3
  real(c_double) :: xyz(3, nodes), uvw(3, nodes)
  integer(c_int32_t) :: types(cells), status(lanes)
  integer(c_int64_t) :: offsets(cells + 1), conn(4 * cells)
  real(c_double) :: mass(lanes), area(lanes), x(lanes), y(lanes), v(lanes), x_exact(lanes), v_exact(lanes)
  real(c_double) :: t, u, k, w, kw, worst
  type(c_ptr) :: builder, field, batch
  integer :: i, j, c, p, step

  print '(a, a, a)', 'icetraj ', icetraj_version(), ' through its Fortran module'

  ! ---- the host's mesh: 10 m x 2 m of nx x ny quadrilaterals, counterclockwise, 0-based nodes
  p = 0
  do j = 0, ny
    do i = 0, nx
      p = p + 1
      xyz(:, p) = [10d0 * i / nx, 2d0 * j / ny, 0d0]
    end do
  end do
  offsets(1) = 0
  c = 0
  do j = 0, ny - 1
    do i = 0, nx - 1
      c = c + 1
      types(c) = 9
      conn(4 * c - 3:4 * c) = [node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)]
      offsets(c + 1) = 4 * c
    end do
  end do
  uvw = 0
  uvw(1, :) = gust(0d0)
  call check(icetraj_field_builder_new(2_c_int, builder), 'icetraj_field_builder_new')
  call check(icetraj_field_builder_nodes(builder, int(nodes, c_int64_t), xyz), 'icetraj_field_builder_nodes')
  call check(icetraj_field_builder_cells(builder, int(cells, c_int64_t), types, offsets, conn), &
             'icetraj_field_builder_cells')
  call check(icetraj_field_builder_velocity(builder, int(nodes, c_int64_t), uvw), 'icetraj_field_builder_velocity')
  call check(icetraj_field_build(builder, field), 'icetraj_field_build')
  call icetraj_field_builder_free(builder)

  ! ---- the fragments
  call check(icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_SPHERE_DRAG, int(lanes, c_int64_t), batch), &
             'icetraj_batch_new')
  call check(icetraj_batch_set_integration(batch, 1d-4, 10d0, [0d0, 0d0, 0d0], rho), 'icetraj_batch_set_integration')
  do i = 1, lanes
    mass(i) = 1d-3 * i
    area(i) = 1d-3
    y(i) = 0.2d0 * i
  end do
  x_exact = 0.5d0
  v_exact = 0
  call check(icetraj_batch_set_param(batch, 'mass', mass), 'set mass')
  call check(icetraj_batch_set_param(batch, 'area', area), 'set area')
  call check(icetraj_batch_set_state(batch, 'x', x_exact), 'set x')
  call check(icetraj_batch_set_state(batch, 'y', y), 'set y')
  call check(icetraj_batch_start(batch), 'icetraj_batch_start')

  ! ---- the host's time steps: a new solution in place, then the fragments advanced with it
  worst = 0
  do step = 0, 149
    t = step * h
    u = gust(t)
    uvw(1, :) = u
    call check(icetraj_field_set_velocity(field, int(nodes, c_int64_t), uvw), 'icetraj_field_set_velocity')
    call check(icetraj_batch_advance(batch, field, t + h), 'icetraj_batch_advance')
    call check(icetraj_batch_get_state(batch, 'x', x), 'get x')
    call check(icetraj_batch_get_state(batch, 'u', v), 'get u')
    do i = 1, lanes
      k = 0.5d0 * rho * cd * area(i) / mass(i)
      w = v_exact(i) - u
      kw = k * abs(w) * h
      x_exact(i) = x_exact(i) + u * h + sign(1d0, w) * log(1d0 + kw) / k
      v_exact(i) = u + w / (1 + kw)
      worst = max(worst, abs(x(i) - x_exact(i)) / abs(x_exact(i)), abs(v(i) - v_exact(i)) / u)
    end do
    if (mod(step, 50) == 49) print '(a, f6.3, a, f8.4, a, f10.6, a, f10.6, a)', 't = ', t + h, ' s: air ', u, &
        ' m/s, fragment 1 at x = ', x(1), ' m (closed form ', x_exact(1), ' m)'
  end do
  call check(icetraj_batch_status(batch, int(lanes, c_int64_t), status), 'icetraj_batch_status')
  call icetraj_batch_free(batch)
  call icetraj_field_free(field)
  print '(a, es10.3, a, i0, a, i0, a)', 'largest relative difference from the closed form: ', worst, '; ', &
      count(status == ICETRAJ_LANE_ACTIVE), ' of ', lanes, ' fragments in flight'
  if (worst >= 1d-9 .or. any(status /= ICETRAJ_LANE_ACTIVE)) stop 1

contains

  integer(c_int64_t) function node(i, j)
    integer, intent(in) :: i, j
    node = i + (nx + 1) * j
  end function

  real(c_double) function gust(time)
    real(c_double), intent(in) :: time
    gust = 20d0 + 5d0 * sin(40d0 * time)
  end function

  !> Stops the program with icetraj's message when a call fails.
  subroutine check(s, what)
    integer(c_int), intent(in) :: s
    character(len=*), intent(in) :: what
    if (s /= ICETRAJ_OK) then
      print '(a, a, a, i0, a, a)', 'host_solver: ', what, ' failed (status ', s, '): ', icetraj_last_error()
      stop 2
    end if
  end subroutine

end program host_solver
