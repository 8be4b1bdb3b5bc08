openapi: 3.1.0
info:
  title: spinedose
  description: 'Lower-back risk of seat shock and vibration: ISO 2631-5 (S_ed, R), ISO 2631-1 / EU 2002/44/EC (a_w, VDV, A(8)), a 4-body spine model and the Ayari injury risk factor. Errors are RFC 9457 problem+json.'
  license:
    name: MIT OR Apache-2.0
  version: 0.1.0
paths:
  /api/v1/assessments:
    get:
      tags:
      - assessments
      summary: List assessments, newest first.
      operationId: list
      parameters:
      - name: status
        in: query
        required: false
        schema:
          $ref: '#/components/schemas/Status'
      - name: recording_id
        in: query
        required: false
        schema:
          type: string
      - name: operator_id
        in: query
        description: The recording's operator.
        required: false
        schema:
          type: string
      - name: vehicle_id
        in: query
        description: The recording's vehicle.
        required: false
        schema:
          type: string
      - name: cursor
        in: query
        required: false
        schema:
          type: string
      - name: limit
        in: query
        description: Page size, 1..=500 (default 50).
        required: false
        schema:
          type: integer
          format: int32
          minimum: 0
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Page_AssessmentView'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    post:
      tags:
      - assessments
      summary: Queue an assessment of a recording.
      operationId: create
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/NewAssessment'
        required: true
      responses:
        '202':
          description: Queued
          headers:
            Location:
              schema:
                type: string
              description: Path to poll
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AssessmentView'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such recording for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: An exposure or subject field is out of range
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: Queue full (see Retry-After)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/assessments/{id}:
    get:
      tags:
      - assessments
      summary: Status, progress and (when done) the report of an assessment.
      operationId: get
      parameters:
      - name: id
        in: path
        description: Assessment id
        required: true
        schema:
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AssessmentView'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/assessments/{id}/plots/{name}:
    get:
      tags:
      - assessments
      summary: |-
        An SVG plot of a done assessment: `seat_acceleration`, `l5s1_force`, `seat_force`, `r_by_year`
        (with the ISO 2631-5 R bands 0.8 and 1.2), `irf_curve` (with the 30 % line).
      operationId: plot
      parameters:
      - name: id
        in: path
        required: true
        schema:
          type: string
      - name: name
        in: path
        description: Plot name with `.svg`, e.g. `r_by_year.svg`
        required: true
        schema:
          type: string
      responses:
        '200':
          description: SVG image
          content:
            image/svg+xml:
              schema:
                type: string
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Not done yet
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/assessments/{id}/series/{signal}:
    get:
      tags:
      - assessments
      summary: |-
        A model time series of a done assessment (`seat_z`, `pelvis_z`, `lower_torso_z`, `upper_torso_z`,
        `head_neck_z`, `seat_force`, `l5s1_force`).
      operationId: series
      parameters:
      - name: id
        in: path
        required: true
        schema:
          type: string
      - name: signal
        in: path
        description: Signal name
        required: true
        schema:
          type: string
      - name: max_points
        in: query
        description: Most points returned (min/max decimation), 2..=10000, default 2000.
        required: false
        schema:
          type: integer
          minimum: 0
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SeriesView'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Not done yet
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/recordings:
    get:
      tags:
      - recordings
      summary: List recordings, newest first.
      operationId: list_recordings
      parameters:
      - name: operator_id
        in: query
        required: false
        schema:
          type: string
      - name: vehicle_id
        in: query
        required: false
        schema:
          type: string
      - name: cursor
        in: query
        description: The previous page's `next_cursor`.
        required: false
        schema:
          type: string
      - name: limit
        in: query
        description: Page size, 1..=500 (default 50).
        required: false
        schema:
          type: integer
          format: int32
          minimum: 0
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Page_RecordingSummary'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    post:
      tags:
      - recordings
      summary: Upload a recording.
      description: |-
        The body is the file (`text/csv`, `application/json`, `application/octet-stream` = raw f32 LE x,y,z) or
        `multipart/form-data` with a `file` part and an optional `metadata` JSON part (labels). Decoding options
        and labels are query parameters. With `Idempotency-Key`, a repeat of the same request returns the first
        result; the same key with a different request is 422.
      operationId: upload
      parameters:
      - name: format
        in: query
        description: '`csv`, `json` or `raw-f32le`; inferred from the content type or file name when absent.'
        required: false
        schema:
          type: string
      - name: units
        in: query
        description: '`m/s2`, `g` or `mg`; inferred from the header or defaulting to m/s².'
        required: false
        schema:
          type: string
      - name: sample_rate_hz
        in: query
        description: Required for raw-f32le and for CSV without a time column.
        required: false
        schema:
          type: number
          format: double
      - name: axis_map
        in: query
        description: Axis mapping to ISO basicentric axes, e.g. `x=-y,y=x,z=z`.
        required: false
        schema:
          type: string
      - name: resample_irregular
        in: query
        description: Resample a recording with irregular timestamps instead of refusing it.
        required: false
        schema:
          type: boolean
      - name: file_name
        in: query
        required: false
        schema:
          type: string
      - name: operator_id
        in: query
        required: false
        schema:
          type: string
      - name: vehicle_id
        in: query
        required: false
        schema:
          type: string
      - name: measured_at
        in: query
        required: false
        schema:
          type: string
      - name: Idempotency-Key
        in: header
        description: Makes a retried upload return the first result
        required: false
        schema:
          type:
          - string
          - 'null'
      requestBody:
        description: The recording file, or multipart with `file` and `metadata`
        content:
          application/json:
            schema:
              type: object
          application/octet-stream:
            schema:
              type: array
              items:
                type: integer
                format: int32
                minimum: 0
          multipart/form-data:
            schema:
              type: object
          text/csv:
            schema:
              type: string
        required: true
      responses:
        '200':
          description: A repeat of an idempotent upload
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '201':
          description: Stored
          headers:
            Location:
              schema:
                type: string
              description: Path of the recording
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '400':
          description: Bad query parameter
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Larger than the upload limit
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported content type
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: The file is not a valid recording (with line, column, field)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/recordings/{id}:
    get:
      tags:
      - recordings
      summary: Get a recording's summary.
      operationId: get_recording
      parameters:
      - name: id
        in: path
        description: Recording id
        required: true
        schema:
          type: string
      responses:
        '200':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such recording for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    delete:
      tags:
      - recordings
      summary: Delete a recording. Refused with 409 while assessments refer to it (delete is not cascaded to them).
      operationId: delete_recording
      parameters:
      - name: id
        in: path
        description: Recording id
        required: true
        schema:
          type: string
      responses:
        '204':
          description: Deleted
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Assessments refer to the recording
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /healthz:
    get:
      tags:
      - operations
      summary: Alive.
      operationId: healthz
      responses:
        '200':
          content:
            text/plain:
              schema:
                type: string
  /metrics:
    get:
      tags:
      - operations
      summary: |-
        Prometheus metrics: `http_request_duration_seconds` by route, `spinedose_jobs` by state (queue depth is
        `state="queued"`), `spinedose_job_duration_seconds`.
      operationId: metrics
      responses:
        '200':
          description: Prometheus text format
          content:
            text/plain:
              schema:
                type: string
  /readyz:
    get:
      tags:
      - operations
      summary: 'Ready: the database answers and every migration is applied.'
      operationId: readyz
      responses:
        '200':
          content:
            text/plain:
              schema:
                type: string
        '500':
          description: Not ready
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
components:
  schemas:
    AssessmentView:
      type: object
      description: An assessment and, when done, its report.
      required:
      - id
      - recording_id
      - status
      - progress
      - attempts
      - created_at
      - request
      properties:
        attempts:
          type: integer
          format: int64
        created_at:
          type: string
        error:
          oneOf:
          - $ref: '#/components/schemas/Problem'
            description: Why the assessment failed.
          - type: 'null'
        finished_at:
          type:
          - string
          - 'null'
        id:
          type: string
        progress:
          type: number
          format: double
          description: 0..1.
        recording_id:
          type: string
        report:
          type:
          - object
          - 'null'
          description: The report when status is done (the same object `spinedose analyze` prints).
        request:
          type: object
        started_at:
          type:
          - string
          - 'null'
        status:
          $ref: '#/components/schemas/Status'
    AxisMeans:
      type: object
      description: 'Mean per axis in m/s² (≈ 9.81 on z for a DC-coupled sensor: the detected gravity).'
      required:
      - x
      - y
      - z
      properties:
        x:
          type: number
          format: double
        y:
          type: number
          format: double
        z:
          type: number
          format: double
    ExposureBody:
      type: object
      description: Exposure; every field defaults as in the CLI (8 h, 240 days, from age 20 for 45 years).
      properties:
        age_start_years:
          type:
          - number
          - 'null'
          format: double
        daily_exposure_h:
          type:
          - number
          - 'null'
          format: double
        days_per_year:
          type:
          - number
          - 'null'
          format: double
        exposure_years:
          type:
          - number
          - 'null'
          format: double
          description: Whole years.
      additionalProperties: false
    GravityRemovalName:
      type: string
      description: How gravity/DC is removed before the assessment (`mean` by default, as the CLI).
      enum:
      - mean
      - none
    Labels:
      type: object
      description: Labels a client attaches to a recording.
      properties:
        measured_at:
          type:
          - string
          - 'null'
          description: When the recording was measured (RFC 3339 or free text, as the client sent it).
        operator_id:
          type:
          - string
          - 'null'
        vehicle_id:
          type:
          - string
          - 'null'
    NewAssessment:
      type: object
      description: What to assess.
      required:
      - recording_id
      properties:
        exposure:
          $ref: '#/components/schemas/ExposureBody'
        gravity_removal:
          $ref: '#/components/schemas/GravityRemovalName'
        recording_id:
          type: string
        subject:
          $ref: '#/components/schemas/SubjectBody'
      additionalProperties: false
    Page_AssessmentView:
      type: object
      description: Cursor pagination envelope.
      required:
      - items
      properties:
        items:
          type: array
          items:
            type: object
            description: An assessment and, when done, its report.
            required:
            - id
            - recording_id
            - status
            - progress
            - attempts
            - created_at
            - request
            properties:
              attempts:
                type: integer
                format: int64
              created_at:
                type: string
              error:
                oneOf:
                - $ref: '#/components/schemas/Problem'
                  description: Why the assessment failed.
                - type: 'null'
              finished_at:
                type:
                - string
                - 'null'
              id:
                type: string
              progress:
                type: number
                format: double
                description: 0..1.
              recording_id:
                type: string
              report:
                type:
                - object
                - 'null'
                description: The report when status is done (the same object `spinedose analyze` prints).
              request:
                type: object
              started_at:
                type:
                - string
                - 'null'
              status:
                $ref: '#/components/schemas/Status'
        next_cursor:
          type:
          - string
          - 'null'
          description: Pass as `cursor` to get the next page; absent on the last page.
    Page_RecordingSummary:
      type: object
      description: Cursor pagination envelope.
      required:
      - items
      properties:
        items:
          type: array
          items:
            allOf:
            - $ref: '#/components/schemas/Labels'
            - type: object
              required:
              - id
              - created_at
              - format
              - units
              - sample_rate_hz
              - samples
              - duration_s
              - detected_gravity_ms2
              - warnings
              - source
              properties:
                created_at:
                  type: string
                detected_gravity_ms2:
                  $ref: '#/components/schemas/AxisMeans'
                duration_s:
                  type: number
                  format: double
                file_name:
                  type:
                  - string
                  - 'null'
                format:
                  type: string
                id:
                  type: string
                sample_rate_hz:
                  type: number
                  format: double
                samples:
                  type: integer
                  format: int64
                  minimum: 0
                source:
                  type: object
                  description: What the decoder learnt about the source (time column, start time, columns, …).
                units:
                  type: string
                warnings:
                  type: array
                  items:
                    $ref: '#/components/schemas/WarningView'
            description: What the service stored.
        next_cursor:
          type:
          - string
          - 'null'
          description: Pass as `cursor` to get the next page; absent on the last page.
    Problem:
      type: object
      description: RFC 9457 problem details; `line`, `column` and `field` locate a bad upload or request field.
      required:
      - type
      - title
      - status
      - detail
      - instance
      properties:
        column:
          type:
          - integer
          - 'null'
          format: int64
          minimum: 0
        detail:
          type: string
        field:
          type:
          - string
          - 'null'
        instance:
          type: string
          description: The request path the problem occurred on.
        line:
          type:
          - integer
          - 'null'
          format: int64
          minimum: 0
        status:
          type: integer
          format: int32
          minimum: 0
        title:
          type: string
        type:
          type: string
          description: A URI reference naming the kind of problem (`/problems/<kind>`).
    RecordingSummary:
      allOf:
      - $ref: '#/components/schemas/Labels'
      - type: object
        required:
        - id
        - created_at
        - format
        - units
        - sample_rate_hz
        - samples
        - duration_s
        - detected_gravity_ms2
        - warnings
        - source
        properties:
          created_at:
            type: string
          detected_gravity_ms2:
            $ref: '#/components/schemas/AxisMeans'
          duration_s:
            type: number
            format: double
          file_name:
            type:
            - string
            - 'null'
          format:
            type: string
          id:
            type: string
          sample_rate_hz:
            type: number
            format: double
          samples:
            type: integer
            format: int64
            minimum: 0
          source:
            type: object
            description: What the decoder learnt about the source (time column, start time, columns, …).
          units:
            type: string
          warnings:
            type: array
            items:
              $ref: '#/components/schemas/WarningView'
      description: What the service stored.
    SeriesPoints:
      type: object
      description: 'A decimated signal: times in seconds and values, of equal length.'
      required:
      - t_s
      - values
      properties:
        t_s:
          type: array
          items:
            type: number
            format: double
        values:
          type: array
          items:
            type: number
            format: float
    SeriesView:
      allOf:
      - $ref: '#/components/schemas/SeriesPoints'
      - type: object
        required:
        - signal
        - unit
        properties:
          signal:
            type: string
          unit:
            type: string
            description: 'Unit of `values`: m/s² for accelerations, N for forces.'
      description: A model time series, min/max decimated.
    Status:
      type: string
      description: Job state.
      enum:
      - queued
      - running
      - done
      - failed
    SubjectBody:
      type: object
      description: The operator; age defaults to age_start + exposure_years, body mass to 75 kg.
      properties:
        age_years:
          type:
          - number
          - 'null'
          format: double
        body_mass_kg:
          type:
          - number
          - 'null'
          format: double
      additionalProperties: false
    WarningView:
      type: object
      description: A warning that did not stop decoding.
      required:
      - code
      - message
      properties:
        code:
          type: string
        message:
          type: string
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: An API key from `spinedose keys create`
tags:
- name: recordings
  description: Seat acceleration recordings
- name: assessments
  description: Assessments (durable jobs), reports, series and plots
- name: operations
  description: Health, readiness and metrics
