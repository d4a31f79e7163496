! icetraj: the Fortran 2003 module over the C API (icetraj.h, docs/api.md), by iso_c_binding.
!
! Handles are type(c_ptr) (c_null_ptr when none); every call is a function returning the C API's
! status (ICETRAJ_OK = 0), and icetraj_last_error() gives the message. The calls that take or give
! text take and give Fortran strings here (trailing blanks of an argument are dropped); the others
! are the C functions themselves. Arrays are passed as they are: points and vectors as xyz(3, n)
! (x, y, z of a point together, as Fortran stores xyz(:, i)), node and cell indices 0-based, SI.
module icetraj
  use, intrinsic :: iso_c_binding, only: c_char, c_double, c_int, c_int32_t, c_int64_t, c_null_char, c_ptr, &
                                         c_null_ptr, c_associated, c_f_pointer, c_loc, c_size_t
  implicit none
  private

  ! ---- constants (icetraj.h) ----------------------------------------------------------------------
  integer(c_int), parameter, public :: ICETRAJ_OK = 0, ICETRAJ_ERROR_INPUT = 1, ICETRAJ_ERROR_IO = 2, &
                                       ICETRAJ_ERROR_STATE = 3, ICETRAJ_ERROR_MEMORY = 4, ICETRAJ_ERROR_INTERNAL = 5
  integer(c_int), parameter, public :: ICETRAJ_MODEL_3DOF = 3, ICETRAJ_MODEL_4DOF = 4, ICETRAJ_MODEL_6DOF = 6
  integer(c_int), parameter, public :: ICETRAJ_AERO_FLAT_PLATE_EMPIRICAL = 0, ICETRAJ_AERO_FLAT_PLATE_6DOF = 1, &
                                       ICETRAJ_AERO_SPHERE_DRAG = 2, ICETRAJ_AERO_NONE = 3
  integer(c_int), parameter, public :: ICETRAJ_LANE_ACTIVE = 0, ICETRAJ_LANE_CROSSED = 1, ICETRAJ_LANE_IMPACT = 2, &
                                       ICETRAJ_LANE_LEFT_DOMAIN = 3, ICETRAJ_LANE_TIMEOUT = 4, ICETRAJ_LANE_FAILED = 5
  integer(c_int), parameter, public :: ICETRAJ_OUTSIDE_STOP = 0, ICETRAJ_OUTSIDE_FREESTREAM = 1
  integer(c_int), parameter, public :: ICETRAJ_SHAPE_SQUARE_PLATE = 0, ICETRAJ_SHAPE_RECTANGULAR_PLATE = 1

  ! ---- the C functions that take no text: called as they are -----------------------------------
  public :: icetraj_set_threads, icetraj_case_free, icetraj_result_size, icetraj_result_free
  public :: icetraj_field_uniform, icetraj_field_builder_new, icetraj_field_builder_nodes, icetraj_field_builder_cells
  public :: icetraj_field_builder_velocity, icetraj_field_builder_density, icetraj_field_builder_outside
  public :: icetraj_field_build, icetraj_field_builder_free, icetraj_field_set_velocity, icetraj_field_set_density
  public :: icetraj_field_size, icetraj_field_sample, icetraj_field_free
  public :: icetraj_batch_new, icetraj_batch_set_integration, icetraj_batch_set_stop_plane, icetraj_batch_set_plate
  public :: icetraj_batch_start, icetraj_batch_advance, icetraj_batch_status, icetraj_batch_free
  ! ---- the calls with text: Fortran strings in and out -------------------------------------------
  public :: icetraj_version, icetraj_last_error
  public :: icetraj_case_load, icetraj_case_from_yaml, icetraj_case_set, icetraj_case_json, icetraj_run
  public :: icetraj_result_column_name, icetraj_result_column, icetraj_result_reason, icetraj_result_probability
  public :: icetraj_result_summary_json
  public :: icetraj_field_read, icetraj_field_builder_boundary, icetraj_field_boundary_name
  public :: icetraj_batch_set_param, icetraj_batch_set_state, icetraj_batch_get_state, icetraj_batch_event

  interface
    ! -- status, errors, version, threads
    integer(c_int) function icetraj_set_threads(threads) bind(c, name='icetraj_set_threads')
      import :: c_int
      integer(c_int), value :: threads
    end function
    type(c_ptr) function c_version() bind(c, name='icetraj_version')
      import :: c_ptr
    end function
    type(c_ptr) function c_last_error() bind(c, name='icetraj_last_error')
      import :: c_ptr
    end function
    integer(c_size_t) function c_strlen(s) bind(c, name='strlen')
      import :: c_ptr, c_size_t
      type(c_ptr), value :: s
    end function

    ! -- cases and campaigns
    integer(c_int) function c_case_load(path, out) bind(c, name='icetraj_case_load')
      import :: c_int, c_char, c_ptr
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), intent(out) :: out
    end function
    integer(c_int) function c_case_from_yaml(yaml, base_dir, out) bind(c, name='icetraj_case_from_yaml')
      import :: c_int, c_char, c_ptr
      character(kind=c_char), intent(in) :: yaml(*)
      type(c_ptr), value :: base_dir
      type(c_ptr), intent(out) :: out
    end function
    integer(c_int) function c_case_set(c, key, value) bind(c, name='icetraj_case_set')
      import :: c_int, c_char, c_ptr
      type(c_ptr), value :: c
      character(kind=c_char), intent(in) :: key(*), value(*)
    end function
    integer(c_int) function c_case_json(c, json) bind(c, name='icetraj_case_json')
      import :: c_int, c_ptr
      type(c_ptr), value :: c
      type(c_ptr), intent(out) :: json
    end function
    subroutine icetraj_case_free(c) bind(c, name='icetraj_case_free')
      import :: c_ptr
      type(c_ptr), value :: c
    end subroutine
    integer(c_int) function c_run(c, out_dir, threads, out) bind(c, name='icetraj_run')
      import :: c_int, c_ptr
      type(c_ptr), value :: c, out_dir
      integer(c_int), value :: threads
      type(c_ptr), intent(out) :: out
    end function
    integer(c_int) function icetraj_result_size(r, samples, columns) bind(c, name='icetraj_result_size')
      import :: c_int, c_int64_t, c_ptr
      type(c_ptr), value :: r
      integer(c_int64_t), intent(out) :: samples
      integer(c_int), intent(out) :: columns
    end function
    integer(c_int) function c_result_column_name(r, column, name) bind(c, name='icetraj_result_column_name')
      import :: c_int, c_ptr
      type(c_ptr), value :: r
      integer(c_int), value :: column
      type(c_ptr), intent(out) :: name
    end function
    integer(c_int) function c_result_column(r, name, values, n) bind(c, name='icetraj_result_column')
      import :: c_int, c_char, c_double, c_int64_t, c_ptr
      type(c_ptr), value :: r
      character(kind=c_char), intent(in) :: name(*)
      real(c_double), intent(out) :: values(*)
      integer(c_int64_t), value :: n
    end function
    integer(c_int) function c_result_reason(r, sample, reason) bind(c, name='icetraj_result_reason')
      import :: c_int, c_int64_t, c_ptr
      type(c_ptr), value :: r
      integer(c_int64_t), value :: sample
      type(c_ptr), intent(out) :: reason
    end function
    integer(c_int) function c_result_probability(r, target, p, low, high) bind(c, name='icetraj_result_probability')
      import :: c_int, c_char, c_double, c_ptr
      type(c_ptr), value :: r
      character(kind=c_char), intent(in) :: target(*)
      real(c_double), intent(out) :: p, low, high
    end function
    integer(c_int) function c_result_summary_json(r, json) bind(c, name='icetraj_result_summary_json')
      import :: c_int, c_ptr
      type(c_ptr), value :: r
      type(c_ptr), intent(out) :: json
    end function
    subroutine icetraj_result_free(r) bind(c, name='icetraj_result_free')
      import :: c_ptr
      type(c_ptr), value :: r
    end subroutine

    ! -- flowfields
    integer(c_int) function icetraj_field_uniform(u, out) bind(c, name='icetraj_field_uniform')
      import :: c_int, c_double, c_ptr
      real(c_double), intent(in) :: u(3)
      type(c_ptr), intent(out) :: out
    end function
    integer(c_int) function c_field_read(path, velocity, length_scale, velocity_scale, out) &
        bind(c, name='icetraj_field_read')
      import :: c_int, c_char, c_double, c_ptr
      character(kind=c_char), intent(in) :: path(*), velocity(*)
      real(c_double), value :: length_scale, velocity_scale
      type(c_ptr), intent(out) :: out
    end function
    integer(c_int) function icetraj_field_builder_new(dimension, out) bind(c, name='icetraj_field_builder_new')
      import :: c_int, c_ptr
      integer(c_int), value :: dimension
      type(c_ptr), intent(out) :: out
    end function
    integer(c_int) function icetraj_field_builder_nodes(b, n, xyz) bind(c, name='icetraj_field_builder_nodes')
      import :: c_int, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: b
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: xyz(*)
    end function
    integer(c_int) function icetraj_field_builder_cells(b, n, types, offsets, connectivity) &
        bind(c, name='icetraj_field_builder_cells')
      import :: c_int, c_int32_t, c_int64_t, c_ptr
      type(c_ptr), value :: b
      integer(c_int64_t), value :: n
      integer(c_int32_t), intent(in) :: types(*)
      integer(c_int64_t), intent(in) :: offsets(*), connectivity(*)
    end function
    integer(c_int) function c_field_builder_boundary(b, name, is_wall, n, types, offsets, connectivity) &
        bind(c, name='icetraj_field_builder_boundary')
      import :: c_int, c_char, c_int32_t, c_int64_t, c_ptr
      type(c_ptr), value :: b
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int), value :: is_wall
      integer(c_int64_t), value :: n
      integer(c_int32_t), intent(in) :: types(*)
      integer(c_int64_t), intent(in) :: offsets(*), connectivity(*)
    end function
    integer(c_int) function icetraj_field_builder_velocity(b, n, u) bind(c, name='icetraj_field_builder_velocity')
      import :: c_int, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: b
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: u(*)
    end function
    integer(c_int) function icetraj_field_builder_density(b, n, rho) bind(c, name='icetraj_field_builder_density')
      import :: c_int, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: b
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: rho(*)
    end function
    integer(c_int) function icetraj_field_builder_outside(b, policy, freestream) bind(c, name='icetraj_field_builder_outside')
      import :: c_int, c_double, c_ptr
      type(c_ptr), value :: b
      integer(c_int), value :: policy
      real(c_double), intent(in) :: freestream(3)
    end function
    integer(c_int) function icetraj_field_build(b, out) bind(c, name='icetraj_field_build')
      import :: c_int, c_ptr
      type(c_ptr), value :: b
      type(c_ptr), intent(out) :: out
    end function
    subroutine icetraj_field_builder_free(b) bind(c, name='icetraj_field_builder_free')
      import :: c_ptr
      type(c_ptr), value :: b
    end subroutine
    integer(c_int) function icetraj_field_set_velocity(f, n, u) bind(c, name='icetraj_field_set_velocity')
      import :: c_int, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: f
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: u(*)
    end function
    integer(c_int) function icetraj_field_set_density(f, n, rho) bind(c, name='icetraj_field_set_density')
      import :: c_int, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: f
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: rho(*)
    end function
    integer(c_int) function icetraj_field_size(f, nodes, cells, boundaries) bind(c, name='icetraj_field_size')
      import :: c_int, c_int64_t, c_ptr
      type(c_ptr), value :: f
      integer(c_int64_t), intent(out) :: nodes, cells
      integer(c_int), intent(out) :: boundaries
    end function
    integer(c_int) function c_field_boundary_name(f, boundary, name) bind(c, name='icetraj_field_boundary_name')
      import :: c_int, c_ptr
      type(c_ptr), value :: f
      integer(c_int), value :: boundary
      type(c_ptr), intent(out) :: name
    end function
    ! cell: pass c_null_ptr, or c_loc of an integer(c_int64_t) array of n
    integer(c_int) function icetraj_field_sample(f, n, xyz, uvw, cell) bind(c, name='icetraj_field_sample')
      import :: c_int, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: f
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: xyz(*)
      real(c_double), intent(out) :: uvw(*)
      type(c_ptr), value :: cell
    end function
    subroutine icetraj_field_free(f) bind(c, name='icetraj_field_free')
      import :: c_ptr
      type(c_ptr), value :: f
    end subroutine

    ! -- batches
    integer(c_int) function icetraj_batch_new(model, aero, n, out) bind(c, name='icetraj_batch_new')
      import :: c_int, c_int64_t, c_ptr
      integer(c_int), value :: model, aero
      integer(c_int64_t), value :: n
      type(c_ptr), intent(out) :: out
    end function
    integer(c_int) function icetraj_batch_set_integration(b, dt, t_max, gravity, air_density) &
        bind(c, name='icetraj_batch_set_integration')
      import :: c_int, c_double, c_ptr
      type(c_ptr), value :: b
      real(c_double), value :: dt, t_max, air_density
      real(c_double), intent(in) :: gravity(3)
    end function
    integer(c_int) function icetraj_batch_set_stop_plane(b, point, normal) bind(c, name='icetraj_batch_set_stop_plane')
      import :: c_int, c_double, c_ptr
      type(c_ptr), value :: b
      real(c_double), intent(in) :: point(3), normal(3)
    end function
    integer(c_int) function c_batch_set_param(b, name, n, values) bind(c, name='icetraj_batch_set_param')
      import :: c_int, c_char, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: b
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: values(*)
    end function
    integer(c_int) function icetraj_batch_set_plate(b, shape, length, breadth, thickness, density) &
        bind(c, name='icetraj_batch_set_plate')
      import :: c_int, c_double, c_ptr
      type(c_ptr), value :: b
      integer(c_int), value :: shape
      real(c_double), value :: length, breadth, thickness, density
    end function
    integer(c_int) function c_batch_set_state(b, name, n, values) bind(c, name='icetraj_batch_set_state')
      import :: c_int, c_char, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: b
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int64_t), value :: n
      real(c_double), intent(in) :: values(*)
    end function
    integer(c_int) function c_batch_get_state(b, name, n, values) bind(c, name='icetraj_batch_get_state')
      import :: c_int, c_char, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: b
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int64_t), value :: n
      real(c_double), intent(out) :: values(*)
    end function
    integer(c_int) function icetraj_batch_start(b) bind(c, name='icetraj_batch_start')
      import :: c_int, c_ptr
      type(c_ptr), value :: b
    end function
    integer(c_int) function icetraj_batch_advance(b, f, t_end) bind(c, name='icetraj_batch_advance')
      import :: c_int, c_double, c_ptr
      type(c_ptr), value :: b, f
      real(c_double), value :: t_end
    end function
    integer(c_int) function icetraj_batch_status(b, n, status) bind(c, name='icetraj_batch_status')
      import :: c_int, c_int32_t, c_int64_t, c_ptr
      type(c_ptr), value :: b
      integer(c_int64_t), value :: n
      integer(c_int32_t), intent(out) :: status(*)
    end function
    integer(c_int) function c_batch_event(b, lane, t, xyz, uvw, boundary) bind(c, name='icetraj_batch_event')
      import :: c_int, c_int64_t, c_double, c_ptr
      type(c_ptr), value :: b
      integer(c_int64_t), value :: lane
      real(c_double), intent(out) :: t, xyz(3), uvw(3)
      type(c_ptr), intent(out) :: boundary
    end function
    subroutine icetraj_batch_free(b) bind(c, name='icetraj_batch_free')
      import :: c_ptr
      type(c_ptr), value :: b
    end subroutine
  end interface

contains

  ! ---- text between Fortran and C ----------------------------------------------------------------

  !> A Fortran string as a NUL-terminated C string (trailing blanks dropped).
  function c_text(s) result(t)
    character(len=*), intent(in) :: s
    character(kind=c_char, len=len_trim(s) + 1) :: t
    t = trim(s) // c_null_char
  end function

  !> A C string the API gives (NULL: "") as a Fortran string.
  function f_text(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer :: n, i
    if (.not. c_associated(p)) then
      s = ''
      return
    end if
    n = int(c_strlen(p))
    call c_f_pointer(p, chars, [n])
    allocate(character(len=n) :: s)
    do i = 1, n
      s(i:i) = chars(i)
    end do
  end function

  ! ---- status, errors, version ----------------------------------------------------------------------

  !> The project version ("0.2.0").
  function icetraj_version() result(s)
    character(len=:), allocatable :: s
    s = f_text(c_version())
  end function

  !> This thread's message for the last call that failed ("" when none did).
  function icetraj_last_error() result(s)
    character(len=:), allocatable :: s
    s = f_text(c_last_error())
  end function

  ! ---- cases and campaigns ---------------------------------------------------------------------------

  integer(c_int) function icetraj_case_load(path, c)
    character(len=*), intent(in) :: path
    type(c_ptr), intent(out) :: c
    icetraj_case_load = c_case_load(c_text(path), c)
  end function

  !> base_dir: where relative paths start (absent: the working folder).
  integer(c_int) function icetraj_case_from_yaml(yaml, c, base_dir)
    character(len=*), intent(in) :: yaml
    type(c_ptr), intent(out) :: c
    character(len=*), intent(in), optional :: base_dir
    character(kind=c_char), allocatable, target :: dir(:)
    if (present(base_dir)) then
      call to_chars(base_dir, dir)
      icetraj_case_from_yaml = c_case_from_yaml(c_text(yaml), c_loc(dir), c)
    else
      icetraj_case_from_yaml = c_case_from_yaml(c_text(yaml), c_null_ptr, c)
    end if
  end function

  integer(c_int) function icetraj_case_set(c, key, value)
    type(c_ptr), intent(in) :: c
    character(len=*), intent(in) :: key, value
    icetraj_case_set = c_case_set(c, c_text(key), c_text(value))
  end function

  integer(c_int) function icetraj_case_json(c, json)
    type(c_ptr), intent(in) :: c
    character(len=:), allocatable, intent(out) :: json
    type(c_ptr) :: p
    icetraj_case_json = c_case_json(c, p)
    json = f_text(p)
  end function

  !> out_dir: where to write the outputs (absent: nothing is written); threads: 0 for the default.
  integer(c_int) function icetraj_run(c, threads, r, out_dir)
    type(c_ptr), intent(in) :: c
    integer(c_int), intent(in) :: threads
    type(c_ptr), intent(out) :: r
    character(len=*), intent(in), optional :: out_dir
    character(kind=c_char), allocatable, target :: dir(:)
    if (present(out_dir)) then
      call to_chars(out_dir, dir)
      icetraj_run = c_run(c, c_loc(dir), threads, r)
    else
      icetraj_run = c_run(c, c_null_ptr, threads, r)
    end if
  end function

  !> column: 0-based, as in C.
  integer(c_int) function icetraj_result_column_name(r, column, name)
    type(c_ptr), intent(in) :: r
    integer(c_int), intent(in) :: column
    character(len=:), allocatable, intent(out) :: name
    type(c_ptr) :: p
    icetraj_result_column_name = c_result_column_name(r, column, p)
    name = f_text(p)
  end function

  integer(c_int) function icetraj_result_column(r, name, values)
    type(c_ptr), intent(in) :: r
    character(len=*), intent(in) :: name
    real(c_double), intent(out) :: values(:)
    icetraj_result_column = c_result_column(r, c_text(name), values, int(size(values), c_int64_t))
  end function

  integer(c_int) function icetraj_result_reason(r, sample, reason)
    type(c_ptr), intent(in) :: r
    integer(c_int64_t), intent(in) :: sample
    character(len=:), allocatable, intent(out) :: reason
    type(c_ptr) :: p
    icetraj_result_reason = c_result_reason(r, sample, p)
    reason = f_text(p)
  end function

  integer(c_int) function icetraj_result_probability(r, target, p, low, high)
    type(c_ptr), intent(in) :: r
    character(len=*), intent(in) :: target
    real(c_double), intent(out) :: p, low, high
    icetraj_result_probability = c_result_probability(r, c_text(target), p, low, high)
  end function

  integer(c_int) function icetraj_result_summary_json(r, json)
    type(c_ptr), intent(in) :: r
    character(len=:), allocatable, intent(out) :: json
    type(c_ptr) :: p
    icetraj_result_summary_json = c_result_summary_json(r, p)
    json = f_text(p)
  end function

  ! ---- flowfields ---------------------------------------------------------------------------------------

  integer(c_int) function icetraj_field_read(path, velocity, length_scale, velocity_scale, f)
    character(len=*), intent(in) :: path, velocity
    real(c_double), intent(in) :: length_scale, velocity_scale
    type(c_ptr), intent(out) :: f
    icetraj_field_read = c_field_read(c_text(path), c_text(velocity), length_scale, velocity_scale, f)
  end function

  integer(c_int) function icetraj_field_builder_boundary(b, name, is_wall, n, types, offsets, connectivity)
    type(c_ptr), intent(in) :: b
    character(len=*), intent(in) :: name
    logical, intent(in) :: is_wall
    integer(c_int64_t), intent(in) :: n
    integer(c_int32_t), intent(in) :: types(*)
    integer(c_int64_t), intent(in) :: offsets(*), connectivity(*)
    integer(c_int) :: wall
    wall = 0
    if (is_wall) wall = 1
    icetraj_field_builder_boundary = c_field_builder_boundary(b, c_text(name), wall, n, types, offsets, connectivity)
  end function

  !> boundary: 0-based, as in C.
  integer(c_int) function icetraj_field_boundary_name(f, boundary, name)
    type(c_ptr), intent(in) :: f
    integer(c_int), intent(in) :: boundary
    character(len=:), allocatable, intent(out) :: name
    type(c_ptr) :: p
    icetraj_field_boundary_name = c_field_boundary_name(f, boundary, p)
    name = f_text(p)
  end function

  ! ---- batches -------------------------------------------------------------------------------------------

  integer(c_int) function icetraj_batch_set_param(b, name, values)
    type(c_ptr), intent(in) :: b
    character(len=*), intent(in) :: name
    real(c_double), intent(in) :: values(:)
    icetraj_batch_set_param = c_batch_set_param(b, c_text(name), int(size(values), c_int64_t), values)
  end function

  integer(c_int) function icetraj_batch_set_state(b, name, values)
    type(c_ptr), intent(in) :: b
    character(len=*), intent(in) :: name
    real(c_double), intent(in) :: values(:)
    icetraj_batch_set_state = c_batch_set_state(b, c_text(name), int(size(values), c_int64_t), values)
  end function

  integer(c_int) function icetraj_batch_get_state(b, name, values)
    type(c_ptr), intent(in) :: b
    character(len=*), intent(in) :: name
    real(c_double), intent(out) :: values(:)
    icetraj_batch_get_state = c_batch_get_state(b, c_text(name), int(size(values), c_int64_t), values)
  end function

  !> lane: 0-based, as in C; boundary: an impact's boundary name ("" otherwise).
  integer(c_int) function icetraj_batch_event(b, lane, t, xyz, uvw, boundary)
    type(c_ptr), intent(in) :: b
    integer(c_int64_t), intent(in) :: lane
    real(c_double), intent(out) :: t, xyz(3), uvw(3)
    character(len=:), allocatable, intent(out) :: boundary
    type(c_ptr) :: p
    p = c_null_ptr
    icetraj_batch_event = c_batch_event(b, lane, t, xyz, uvw, p)
    boundary = f_text(p)
  end function

  ! ---- helpers ---------------------------------------------------------------------------------------------

  !> s as a NUL-terminated array of C characters (for an optional text argument, by c_loc).
  subroutine to_chars(s, chars)
    character(len=*), intent(in) :: s
    character(kind=c_char), allocatable, intent(out) :: chars(:)
    integer :: i, n
    n = len_trim(s)
    allocate(chars(n + 1))
    do i = 1, n
      chars(i) = s(i:i)
    end do
    chars(n + 1) = c_null_char
  end subroutine

end module icetraj
