<?xml version="1.0" encoding="UTF-8"?>
<WindowElement xmlns="http://windows.lbl.gov">
<FileType>BSDF</FileType>
<Optical>
<Layer>
	<DataDefinition>
		<IncidentDataStructure>Columns</IncidentDataStructure>
	</DataDefinition>
	<WavelengthData>
		<Wavelength unit="Integral">Visible</Wavelength>
		<WavelengthDataBlock>
			<WavelengthDataDirection>Transmission Front</WavelengthDataDirection>
			<ColumnAngleBasis>LBNL/Klems Eighth</ColumnAngleBasis>
			<RowAngleBasis>LBNL/Klems Eighth</RowAngleBasis>
			<ScatteringData>0.1 0.2</ScatteringData>
		</WavelengthDataBlock>
	</WavelengthData>
</Layer>
</Optical>
</WindowElement>
