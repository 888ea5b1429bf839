<?xml version="1.0" encoding="utf-8"?>
<!-- Metals in Mitsuba 0.6 syntax: an anisotropic rough gold (GGX, alphaU/alphaV, extEta), a
     smooth conductor with no material (copper, Mitsuba 0.6's default), a sobol sampler, a
     spherical area light and a dim constant sky given as flat spectra. -->
<scene version="0.6.0">
	<integrator type="path">
		<integer name="maxDepth" value="6"/>
		<boolean name="hideEmitters" value="false"/>
		<boolean name="strictNormals" value="false"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="toWorld">
			<lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="sobol">
			<integer name="sampleCount" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<shape type="sphere">
		<point name="center" x="-0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="roughconductor">
			<string name="distribution" value="ggx"/>
			<float name="alphaU" value="0.05"/>
			<float name="alphaV" value="0.3"/>
			<string name="material" value="Au"/>
			<float name="extEta" value="1"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="conductor"/>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.4, 0.4, 0.45"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="1" y="2.5" z="1.5"/>
		<float name="radius" value="0.3"/>
		<emitter type="area">
			<spectrum name="radiance" value="12"/>
		</emitter>
	</shape>

	<emitter type="constant">
		<spectrum name="radiance" value="0.1"/>
	</emitter>
</scene>
