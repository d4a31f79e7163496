! The README's Fortran example (ctest capi_quickstart_fortran runs it from the source folder).
program quickstart
  use, intrinsic :: iso_c_binding, only: c_double, c_int64_t, c_ptr
  use icetraj
  implicit none
  type(c_ptr) :: c, r, air, b
  real(c_double) :: p, low, high, x(4), y(4)
  integer :: step

  ! A case file, a key set as the file would write it, the campaign in memory.
  call check(icetraj_case_load('cases/uniform_2d_square_mc.yaml', c))
  call check(icetraj_case_set(c, 'monte_carlo.samples', '2000'))
  call check(icetraj_run(c, 0, r))                       ! no out_dir: nothing written
  call check(icetraj_result_probability(r, 'engine_inlet', p, low, high))
  print '(a, f6.4, a, f6.4, a, f6.4, a)', 'P(engine_inlet) = ', p, ', 95% interval [', low, ', ', high, ']'
  call icetraj_result_free(r)
  call icetraj_case_free(c)

  ! Four plates stepped with a host whose air changes at each of its 1 ms steps.
  call check(icetraj_field_uniform([50d0, 0d0, 0d0], air))                  ! m/s
  call check(icetraj_batch_new(ICETRAJ_MODEL_3DOF, ICETRAJ_AERO_FLAT_PLATE_EMPIRICAL, 4_c_int64_t, b))
  call check(icetraj_batch_set_plate(b, ICETRAJ_SHAPE_SQUARE_PLATE, 0.05d0, 0d0, 0.005d0, 917d0))
  call check(icetraj_batch_set_state(b, 'delta', [0.2d0, 0.6d0, 1.0d0, 1.4d0]))  ! rad
  call check(icetraj_batch_start(b))
  do step = 1, 100
    call check(icetraj_field_set_velocity(air, 1_c_int64_t, [50d0 + 0.1d0 * step, 0d0, 0d0]))
    call check(icetraj_batch_advance(b, air, step * 1d-3))                  ! to the host's time, s
  end do
  call check(icetraj_batch_get_state(b, 'x', x))
  call check(icetraj_batch_get_state(b, 'y', y))
  print '(a, 4f8.3)', 'x after 0.1 s (m):', x
  print '(a, 4f8.3)', 'y after 0.1 s (m):', y
  call icetraj_batch_free(b)
  call icetraj_field_free(air)

contains

  subroutine check(status)
    integer, intent(in) :: status
    if (status /= ICETRAJ_OK) then
      print '(a)', icetraj_last_error()
      stop 1
    end if
  end subroutine

end program quickstart
